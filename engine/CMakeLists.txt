# engine/: the fixed-rate loops (kinematic and physics), metrics, the run folder's writer and
# reader. Campaigns (plan, runner, merge) are a library of their own in campaigns/, which nothing
# in the run engine includes.
file(GLOB HYBRIDNAV_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hybridnav_engine ${HYBRIDNAV_ENGINE_SOURCES})
target_link_libraries(hybridnav_engine PUBLIC hybridnav_common hybridnav_worlds hybridnav_controller hybridnav_robots
  hybridnav_options nlohmann_json::nlohmann_json Threads::Threads)
add_subdirectory(campaigns)
