# Controller tests: every tests/controller/test_*.cpp goes into one program.
file(GLOB HYBRIDNAV_CONTROLLER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
hybridnav_add_test(test_controller SOURCES ${HYBRIDNAV_CONTROLLER_TESTS} LIBS hybridnav_controller)
