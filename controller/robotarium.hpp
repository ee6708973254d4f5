#pragma once
// The Robotarium simulator's (`rps` V2) own kinematics, for the runs that must step exactly as it
// does (kinematic.integrator: robotarium) and the barrier pipelines that shape commands as it
// does (controller.barrier_certificate.pipeline: robotarium, robotarium_unicycle):
//  - its pose is the unicycle's reference point, the wheel-axle midpoint (hybridnav's P is
//    lookahead_m ahead of it along the heading);
//  - its step: the wheels of (v, w) clipped to +-MAX_WHEEL_VELOCITY (`_threshold`), then forward
//    Euler of the pose over TIME_STEP and the heading wrapped by atan2(sin, cos);
//  - its si_to_uni_dynamics (create_si_to_uni_dynamics), a velocity of the axle midpoint to (v, w).
// The constants are rps's (robotarium_abc.py), not the scenario's robot: rps thresholds with a
// base length of 0.11 m where the Bullet GRITSbot's axle is 0.105 m.

#include "controller/unicycle.hpp"

#include <cmath>
#include <numbers>

namespace hybridnav::controller {

/// rps's constants (ARobotarium).
struct RobotariumConstants {
  static constexpr double time_step_s = 0.033;                     ///< TIME_STEP
  static constexpr double wheel_radius_m = 0.016;                  ///< WHEEL_RADIUS
  static constexpr double base_length_m = 0.11;                    ///< BASE_LENGTH
  static constexpr double max_linear_velocity_mps = 0.2;           ///< MAX_LINEAR_VELOCITY
  static constexpr double max_wheel_velocity_radps = 0.2 / 0.016;  ///< MAX_WHEEL_VELOCITY (12.5)
  static constexpr double arena[4] = {-1.6, 1.6, -1.0, 1.0};       ///< BOUNDARIES x_min, x_max, y_min, y_max (m)
};

/// rps's `_threshold`: (v, w) to wheel speeds (rps's wheel radius and base length), each wheel
/// clipped to +-MAX_WHEEL_VELOCITY, and back (m/s, rad/s).
inline UnicycleCommand robotarium_threshold(const UnicycleCommand& u) {
  using K = RobotariumConstants;
  const double r = K::wheel_radius_m, l = K::base_length_m, wmax = K::max_wheel_velocity_radps;
  double left = (1.0 / (2.0 * r)) * (2.0 * u.v_mps - l * u.omega_radps);
  double right = (1.0 / (2.0 * r)) * (2.0 * u.v_mps + l * u.omega_radps);
  if (std::abs(left) > wmax) left = std::copysign(wmax, left);
  if (std::abs(right) > wmax) right = std::copysign(wmax, right);
  return UnicycleCommand{(r / 2.0) * (left + right), (r / l) * (right - left)};
}

/// Whether rps's `_validate` would count (v, w) as exceeding the actuator limits (a wheel beyond
/// MAX_WHEEL_VELOCITY before thresholding).
inline bool robotarium_exceeds_wheel_limit(const UnicycleCommand& u) {
  using K = RobotariumConstants;
  const double r = K::wheel_radius_m, l = K::base_length_m;
  const double left = (1.0 / (2.0 * r)) * (2.0 * u.v_mps - l * u.omega_radps);
  const double right = (1.0 / (2.0 * r)) * (2.0 * u.v_mps + l * u.omega_radps);
  return std::abs(left) > K::max_wheel_velocity_radps || std::abs(right) > K::max_wheel_velocity_radps;
}

/// One rps step of a pose (x, y of the axle midpoint in m, theta in rad) under (v, w) already
/// thresholded, over dt (s): forward Euler, theta wrapped to (-pi, pi] by atan2(sin, cos).
inline void robotarium_euler_step(double& x_m, double& y_m, double& theta_rad, const UnicycleCommand& u, double dt_s) {
  const double temp = dt_s * u.v_mps;
  x_m += temp * std::cos(theta_rad);
  y_m += temp * std::sin(theta_rad);
  theta_rad += dt_s * u.omega_radps;
  theta_rad = std::atan2(std::sin(theta_rad), std::cos(theta_rad));
}

/// rps's si_to_uni_dynamics: the world-frame velocity (ux, uy) (m/s) of the axle midpoint at
/// heading theta to v = gain (e . u), w = w_lim atan2(e_perp . u, e . u) / (pi/2).
inline UnicycleCommand robotarium_si_to_uni(double ux, double uy, double theta_rad, double gain,
                                            double angular_limit_radps) {
  const double c = std::cos(theta_rad), s = std::sin(theta_rad);
  const double along = c * ux + s * uy;
  const double across = -s * ux + c * uy;
  return UnicycleCommand{gain * along, angular_limit_radps * std::atan2(across, along) / (std::numbers::pi / 2.0)};
}

}  // namespace hybridnav::controller
