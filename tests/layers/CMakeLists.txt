# The layer order of CMakeLists.txt, enforced: every #include of the sources follows it.
hybridnav_add_test(test_layers SOURCES test_layer_order.cpp LIBS)
