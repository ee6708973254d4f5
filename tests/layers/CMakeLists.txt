# The source tree checked: every #include against the layer graph, every path a doc cites exists.
hybridnav_add_test(test_layers SOURCES test_layer_order.cpp test_doc_paths.cpp LIBS)
