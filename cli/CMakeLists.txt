# Run pictures (the glue between engine/ outputs and render/): a library, so the Python module
# draws snapshots with the same code as the CLI.
add_library(hybridnav_pictures STATIC run_log.cpp run_pictures.cpp)
target_link_libraries(hybridnav_pictures PUBLIC hybridnav_worlds hybridnav_controller hybridnav_render hybridnav_options)

# The hybridnav executable: main.cpp, one source file per subcommand (*_command.cpp), and the
# other glue modules between engine/ and render/ (every other cli/*.cpp).
file(GLOB HYBRIDNAV_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM HYBRIDNAV_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/run_log.cpp ${CMAKE_CURRENT_SOURCE_DIR}/run_pictures.cpp)
add_executable(hybridnav ${HYBRIDNAV_CLI_SOURCES})
target_link_libraries(hybridnav PRIVATE hybridnav_pictures hybridnav_engine hybridnav_render hybridnav_options CLI11::CLI11)
set_target_properties(hybridnav PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
