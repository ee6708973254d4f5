# worlds/: what a scenario describes, as plain structs, and the strict YAML loader (the only
# place YAML is read).
# The distances between chassis circles and obstacle shapes: plain geometry, shared by the
# loader's placement checks and the physics world (which links it without the loader).
add_library(hybridnav_world_geometry STATIC obstacle_distance.cpp robotarium_sensors.cpp)
target_link_libraries(hybridnav_world_geometry PUBLIC hybridnav_options)
add_library(hybridnav_worlds
  scenario_diagnostics.cpp
  scenario_fields.cpp
  strict_yaml_reader.cpp
  scenario_sections.cpp
  scenario_overrides.cpp
  scenario_emitter.cpp
  scenario_loader.cpp
)
target_link_libraries(hybridnav_worlds PUBLIC hybridnav_world_geometry hybridnav_controller hybridnav_options yaml-cpp)
