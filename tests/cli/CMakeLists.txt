# Tests of the hybridnav executable and of the cli/ glue (pictures from runs, campaigns through
# the command line). HYBRIDNAV_BINARY is the path of the built executable.
file(GLOB HYBRIDNAV_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
file(GLOB HYBRIDNAV_CLI_GLUE CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cli/*.cpp)
list(FILTER HYBRIDNAV_CLI_GLUE EXCLUDE REGEX "(main|_command|run_log|run_pictures)\\.cpp$")
if(HYBRIDNAV_CLI_TESTS)
  hybridnav_add_test(test_cli SOURCES ${HYBRIDNAV_CLI_TESTS} ${HYBRIDNAV_CLI_GLUE}
    LIBS hybridnav_pictures hybridnav_engine hybridnav_render CLI11::CLI11)
  target_compile_definitions(test_cli PRIVATE HYBRIDNAV_BINARY="$<TARGET_FILE:hybridnav>")
  add_dependencies(test_cli hybridnav)
endif()
# The long fuzzing run's driver (scripts/fuzz.sh builds it on demand).
add_executable(fuzz_validate EXCLUDE_FROM_ALL fuzz_validate.cpp)
target_link_libraries(fuzz_validate PRIVATE hybridnav_engine hybridnav_options)
