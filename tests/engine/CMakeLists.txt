# Engine tests: every tests/engine/test_*.cpp goes into one program.
file(GLOB HYBRIDNAV_ENGINE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
hybridnav_add_test(test_engine SOURCES ${HYBRIDNAV_ENGINE_TESTS} LIBS hybridnav_engine)
