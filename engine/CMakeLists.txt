# engine/: the fixed-rate loops (kinematic and physics), metrics and run outputs.
include(${CMAKE_CURRENT_SOURCE_DIR}/physics.cmake)

add_library(hybridnav_engine
  controller_setup.cpp
  kinematic_loop.cpp
  run.cpp
  run_clock.cpp
  run_metrics.cpp
  run_output.cpp
)
target_link_libraries(hybridnav_engine PUBLIC hybridnav_worlds hybridnav_controller hybridnav_physics
  hybridnav_options nlohmann_json::nlohmann_json)

# Monte Carlo campaigns (sweep, merge, report), in their own file.
include(${CMAKE_CURRENT_SOURCE_DIR}/campaign.cmake OPTIONAL)
