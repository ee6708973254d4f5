#pragma once
// The unicycle layer: feedback linearization (26) and the differential-drive wheel speeds.
// The uniform scaling F of Section 5 lives in controller_step (it couples all robots).

#include <cmath>

namespace hybridnav::controller {

/// Linear and angular velocity of one unicycle (m/s, rad/s).
struct UnicycleCommand {
  double v_mps{0.0};
  double omega_radps{0.0};
};

/// Left and right wheel angular speeds (rad/s).
struct WheelSpeeds {
  double left_radps{0.0};
  double right_radps{0.0};
};

/// Eq. (26) for one robot: the world-frame velocity (ux, uy) of the point P, L ahead of the axle
/// (m/s, m), becomes (v, w) at heading theta (rad).
inline UnicycleCommand feedback_linearize(double ux, double uy, double theta_rad, double lookahead_m) {
  const double c = std::cos(theta_rad);
  const double s = std::sin(theta_rad);
  return UnicycleCommand{c * ux + s * uy, (-s * ux + c * uy) / lookahead_m};
}

/// The inverse of (26): the world-frame velocity of P (m/s) that (v, w) produces at heading theta.
inline void point_velocity(const UnicycleCommand& u, double theta_rad, double lookahead_m, double& ux, double& uy) {
  const double c = std::cos(theta_rad);
  const double s = std::sin(theta_rad);
  ux = c * u.v_mps - lookahead_m * s * u.omega_radps;
  uy = s * u.v_mps + lookahead_m * c * u.omega_radps;
}

/// Wheel speeds for (v, w): w_L,R = (v -+ w axle / 2) / r (rad/s; r, axle in m).
inline WheelSpeeds wheel_speeds(const UnicycleCommand& u, double wheel_radius_m, double axle_length_m) {
  return WheelSpeeds{(u.v_mps - 0.5 * axle_length_m * u.omega_radps) / wheel_radius_m,
                     (u.v_mps + 0.5 * axle_length_m * u.omega_radps) / wheel_radius_m};
}

/// (v, w) produced by wheel speeds (the forward kinematics of the differential drive).
inline UnicycleCommand from_wheel_speeds(const WheelSpeeds& w, double wheel_radius_m, double axle_length_m) {
  return UnicycleCommand{0.5 * wheel_radius_m * (w.left_radps + w.right_radps),
                         wheel_radius_m * (w.right_radps - w.left_radps) / axle_length_m};
}

}  // namespace hybridnav::controller
