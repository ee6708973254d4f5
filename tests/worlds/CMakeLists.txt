hybridnav_add_test(test_worlds
  SOURCES test_scenario_loader.cpp
  LIBS hybridnav_worlds)
