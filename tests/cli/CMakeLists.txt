# Tests of the hybridnav executable (campaigns, rendering, exit codes, hostile input through the
# command line). HYBRIDNAV_BINARY is the path of the built executable.
file(GLOB HYBRIDNAV_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(HYBRIDNAV_CLI_TESTS)
  hybridnav_add_test(test_cli SOURCES ${HYBRIDNAV_CLI_TESTS} LIBS hybridnav_pictures hybridnav_campaigns
    hybridnav_engine hybridnav_render)
  target_compile_definitions(test_cli PRIVATE HYBRIDNAV_BINARY="$<TARGET_FILE:hybridnav>")
  add_dependencies(test_cli hybridnav)
endif()
# The long fuzzing run's driver (scripts/fuzz.sh mutants builds it on demand).
add_executable(fuzz_validate EXCLUDE_FROM_ALL fuzz_validate.cpp)
target_link_libraries(fuzz_validate PRIVATE hybridnav_engine hybridnav_options)
target_include_directories(fuzz_validate PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # test_files.hpp
