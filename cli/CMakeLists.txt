# The hybridnav executable: one source file per subcommand.
add_executable(hybridnav
  main.cpp
  validate_command.cpp
)
target_link_libraries(hybridnav PRIVATE hybridnav_worlds hybridnav_options CLI11::CLI11)
set_target_properties(hybridnav PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
