# Bare Bullet stepping cost of the physics world (robots/physics_world).
if(TARGET hybridnav_robots)
  hybridnav_add_bench(bench_physics SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_physics.cpp LIBS hybridnav_robots)
endif()
