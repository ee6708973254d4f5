hybridnav_add_test(test_worlds
  SOURCES test_scenario_loader.cpp test_scenario_schema.cpp
  LIBS hybridnav_worlds)
