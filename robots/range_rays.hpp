#pragma once
// Range-sensor rays in the Bullet world: the first robot chassis, arena wall, obstacle body or
// wall segment a ray from a robot's sensor meets (the robot's own body, the ground and the
// running gear are not seen). Static bodies by the world's ray test, robots by Bullet's ray test
// against each reachable chassis cylinder alone (1.6x faster than against their whole compounds).

#include "robots/physics_world.hpp"

#include <cstddef>

namespace hybridnav::robots {

/// Distance (m) from (x, y, z) along the horizontal unit direction (dx, dy) to the first body of
/// the world that robot `self` does not own (chassis of other robots, walls, obstacle bodies), or
/// max_m when there is none within max_m. World frame. Throws std::out_of_range for a bad robot.
[[nodiscard]] double ray_distance(const PhysicsWorld& world, std::size_t self, double x_m, double y_m, double z_m,
                                  double dx, double dy, double max_m);

/// The height of a robot's range sensors above the ground (m): the middle of its chassis cylinder.
[[nodiscard]] double range_sensor_height_m(const worlds::RobotBodySettings& body);

}  // namespace hybridnav::robots
