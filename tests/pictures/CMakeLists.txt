# pictures/ tests: zero-set extraction, and frames built from (synthetic) run folders.
file(GLOB HYBRIDNAV_PICTURES_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
hybridnav_add_test(test_pictures SOURCES ${HYBRIDNAV_PICTURES_TESTS} LIBS hybridnav_pictures)
