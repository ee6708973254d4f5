# Engine tests: every tests/engine/test_*.cpp goes into one program.
file(GLOB HYBRIDNAV_ENGINE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
hybridnav_add_test(test_engine SOURCES ${HYBRIDNAV_ENGINE_TESTS} LIBS hybridnav_engine)
# Campaign tests (engine/campaigns/): their own program, as campaigns are their own library.
file(GLOB HYBRIDNAV_CAMPAIGN_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/campaigns/test_*.cpp)
hybridnav_add_test(test_campaigns SOURCES ${HYBRIDNAV_CAMPAIGN_TESTS} LIBS hybridnav_campaigns)
