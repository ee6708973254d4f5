hybridnav_add_test(test_engine
  SOURCES test_kinematic_run.cpp
  LIBS hybridnav_engine)
# The campaign tests live in their own file.
include(${CMAKE_CURRENT_SOURCE_DIR}/campaign_tests.cmake OPTIONAL)
