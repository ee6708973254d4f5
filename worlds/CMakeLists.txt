# worlds/: what a scenario describes, as plain structs, and the strict YAML loader (the only
# place YAML is read).
add_library(hybridnav_worlds
  obstacle_distance.cpp
  scenario_loader.cpp
)
target_link_libraries(hybridnav_worlds PUBLIC hybridnav_controller hybridnav_options yaml-cpp)
