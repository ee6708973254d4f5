# Differential-drive robot bodies in Bullet (double precision), built from worlds::RobotBodyParams.
add_library(hybridnav_robots STATIC diff_drive_robot.cpp)
target_link_libraries(hybridnav_robots PUBLIC hybridnav_options PkgConfig::BULLET)
