# The hybridnav executable: main.cpp plus one source file per subcommand (*_command.cpp).
file(GLOB HYBRIDNAV_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cpp)
add_executable(hybridnav main.cpp ${HYBRIDNAV_COMMAND_SOURCES})
target_link_libraries(hybridnav PRIVATE hybridnav_engine hybridnav_options CLI11::CLI11)
set_target_properties(hybridnav PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
