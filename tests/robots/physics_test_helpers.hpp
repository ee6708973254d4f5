#pragma once
// Shared helpers of the robot / physics-world tests.

#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>

#include "robots/physics_world.hpp"

namespace hybridnav::test {

/// A world with one robot far from any wall (6 m x 6 m arena), default GRITSbot body.
inline robots::PhysicsWorldSettings single_robot_config(double ground_friction = 1.0, worlds::Pose2 pose = {}) {
  robots::PhysicsWorldSettings c;
  c.arena.x_min_m = -3.0;
  c.arena.x_max_m = 3.0;
  c.arena.y_min_m = -3.0;
  c.arena.y_max_m = 3.0;
  c.ground.wheel_friction = ground_friction;
  c.robots.push_back({"solo", worlds::RobotBodySettings{}, pose});
  return c;
}

/// The same world with Bullet's rigid Coulomb wheel contact instead of the creep model.
inline robots::PhysicsWorldSettings coulomb(robots::PhysicsWorldSettings c) {
  c.ground.contact_model = worlds::WheelContactModel::Coulomb;
  return c;
}

inline double wrap_angle(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

/// Mean forward speed and yaw rate of robot i measured from its pose between settle_s and
/// end_s: forward displacement of each step projected on the mid-step heading, and the
/// unwrapped heading change, each divided by the measured duration.
struct MeanTwist {
  double v_mps{0.0};
  double omega_radps{0.0};
};

inline MeanTwist measure_mean_twist(robots::PhysicsWorld& world, std::size_t i, double settle_s, double end_s) {
  while (world.time_s() < settle_s - 1e-12) world.step();
  const double t0 = world.time_s();
  worlds::Pose2 prev = world.robot(i).pose();
  double forward = 0.0;
  double heading = 0.0;
  while (world.time_s() < end_s - 1e-12) {
    world.step();
    const worlds::Pose2 p = world.robot(i).pose();
    const double dth = wrap_angle(p.theta_rad - prev.theta_rad);
    const double mid = prev.theta_rad + 0.5 * dth;
    forward += (p.x_m - prev.x_m) * std::cos(mid) + (p.y_m - prev.y_m) * std::sin(mid);
    heading += dth;
    prev = p;
  }
  const double duration = world.time_s() - t0;
  return {forward / duration, heading / duration};
}

inline bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

}  // namespace hybridnav::test
