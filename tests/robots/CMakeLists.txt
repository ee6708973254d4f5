# Robot body and physics world tests (Bullet).
hybridnav_add_test(test_robots SOURCES test_diff_drive_robot.cpp test_physics_world.cpp test_wheel_creep.cpp test_physics_profiles.cpp LIBS hybridnav_robots)
