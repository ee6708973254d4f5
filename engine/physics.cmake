# Bullet physics world (included from engine/CMakeLists.txt).
add_library(hybridnav_physics STATIC ${CMAKE_CURRENT_LIST_DIR}/physics_world.cpp)
target_link_libraries(hybridnav_physics PUBLIC hybridnav_robots hybridnav_world_geometry hybridnav_options PkgConfig::BULLET)
