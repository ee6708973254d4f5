# common/ tests (the base layer): numbers as text, quantiles, random streams.
file(GLOB HYBRIDNAV_COMMON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
hybridnav_add_test(test_common SOURCES ${HYBRIDNAV_COMMON_TESTS} LIBS hybridnav_common)
