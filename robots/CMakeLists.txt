# robots/: everything Bullet. The differential-drive robot (built from worlds::RobotBodySettings) and
# the physics world of a run (ground, walls, obstacle bodies, robots), one library.
add_library(hybridnav_robots STATIC diff_drive_robot.cpp physics_world.cpp range_rays.cpp)
target_link_libraries(hybridnav_robots PUBLIC hybridnav_world_geometry hybridnav_common hybridnav_options PkgConfig::BULLET)
