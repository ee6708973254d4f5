# The hybridnav executable: main.cpp, one source file per subcommand (*_command.cpp), and the
# glue modules between engine/ and render/ (every other cli/*.cpp).
file(GLOB HYBRIDNAV_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(hybridnav ${HYBRIDNAV_CLI_SOURCES})
target_link_libraries(hybridnav PRIVATE hybridnav_engine hybridnav_render hybridnav_options CLI11::CLI11)
set_target_properties(hybridnav PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
