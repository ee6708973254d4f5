# The hybridnav executable: command-line wiring only. main.cpp and one source file per subcommand
# (*_command.cpp); the work is in the layers above.
file(GLOB HYBRIDNAV_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(hybridnav ${HYBRIDNAV_CLI_SOURCES})
target_link_libraries(hybridnav PRIVATE hybridnav_view hybridnav_pictures hybridnav_campaigns hybridnav_engine hybridnav_render
  hybridnav_options CLI11::CLI11)
set_target_properties(hybridnav PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
