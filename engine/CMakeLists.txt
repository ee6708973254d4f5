# engine/: the fixed-rate loops (kinematic and physics), metrics, run outputs, campaigns.
# Every engine/*.cpp belongs to hybridnav_engine except the Bullet world (physics.cmake).
include(${CMAKE_CURRENT_SOURCE_DIR}/physics.cmake)

file(GLOB HYBRIDNAV_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM HYBRIDNAV_ENGINE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/physics_world.cpp)
add_library(hybridnav_engine ${HYBRIDNAV_ENGINE_SOURCES})
target_link_libraries(hybridnav_engine PUBLIC hybridnav_worlds hybridnav_controller hybridnav_physics
  hybridnav_options nlohmann_json::nlohmann_json Threads::Threads)
