hybridnav_add_test(test_controller
  SOURCES test_polynomial.cpp
  LIBS hybridnav_controller)
