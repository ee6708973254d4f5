#pragma once
// The differential drive's odometry as the estimators see it: a robot's wheel geometry (each
// wheel's own radius and the axle), the (v, w) its wheel speeds produce, the body's first-order
// response to a change of the wheel command, and the exact motion of the controlled point P
// (lookahead_m ahead of the axle) under (v, w) held over one tick.

#include "controller/unicycle.hpp"

#include <cmath>
#include <numbers>

namespace hybridnav::controller {

/// A pose of P in the world frame (m, m, rad).
struct PointPose {
  double x_m{0.0};
  double y_m{0.0};
  double theta_rad{0.0};
};

/// A differential drive's geometry: each wheel's effective radius and the axle length (m), and
/// the side slip of its axle on a curve, v_lat = -lateral_slip_s v w (m/s along the body's left
/// axis; outward of the turn; 0: rolling without side slip). lateral_slip_s (s) is the lateral
/// creep's time constant, the robot's mass over its wheels' total side-slip stiffness.
/// speed_lag_s and turn_lag_s (s) are the time constants with which the body's speed and turn
/// rate follow a change of the wheel command (0: at once; wheel_response below).
struct DriveGeometry {
  double left_wheel_radius_m{0.016};
  double right_wheel_radius_m{0.016};
  double axle_length_m{0.105};
  double lateral_slip_s{0.0};
  double speed_lag_s{0.0};
  double turn_lag_s{0.0};
};

/// (v, w) produced by wheel speeds (rad/s) on a drive with wheels of their own radii:
/// v = (rL wL + rR wR) / 2, w = (rR wR - rL wL) / axle (m/s, rad/s).
inline UnicycleCommand drive_motion(const WheelSpeeds& w, const DriveGeometry& g) {
  const double vl = g.left_wheel_radius_m * w.left_radps;
  const double vr = g.right_wheel_radius_m * w.right_radps;
  return UnicycleCommand{0.5 * (vl + vr), (vr - vl) / g.axle_length_m};
}

/// The axle's side slip (m/s, along the body's left axis) under (v, w) on drive g.
inline double lateral_slip_mps(const UnicycleCommand& u, const DriveGeometry& g) {
  return -g.lateral_slip_s * u.v_mps * u.omega_radps;
}

/// The command that moves P (lookahead_m ahead of the axle) as u would without side slip, on a
/// drive that slips by g.lateral_slip_s: the same v, and w' with L w' + v_lat(v, w') = L w, i.e.
/// w' = L w / (L - lateral_slip_s v) (the factor kept within [0.5, 2]). u itself at L = 0 or no slip.
inline UnicycleCommand slip_compensated(const UnicycleCommand& u, const DriveGeometry& g, double lookahead_m) {
  if (g.lateral_slip_s == 0.0 || !(lookahead_m > 0.0)) return u;
  const double denominator = lookahead_m - g.lateral_slip_s * u.v_mps;
  const double factor = denominator > 0.5 * lookahead_m ? std::fmin(2.0, lookahead_m / denominator) : 2.0;
  return UnicycleCommand{u.v_mps, factor * u.omega_radps};
}

/// Each wheel clipped to +-limit (rad/s), as the motors do.
inline WheelSpeeds clip_wheels(const WheelSpeeds& w, double limit_radps) {
  return WheelSpeeds{std::fmax(-limit_radps, std::fmin(limit_radps, w.left_radps)),
                     std::fmax(-limit_radps, std::fmin(limit_radps, w.right_radps))};
}

/// The pose of P after dt (s) under (v, w) held constant: the axle midpoint moves on the exact arc
/// (a straight line when w dt is below 1e-9 rad), plus lateral_mps of side slip along the mid-tick
/// left axis; P stays L (m) ahead of it along the heading.
inline PointPose advance_point_pose(const PointPose& p, const UnicycleCommand& u, double lookahead_m, double dt_s,
                                    double lateral_mps = 0.0) {
  const double dtheta = u.omega_radps * dt_s;
  const double theta1 = p.theta_rad + dtheta;
  const double c0 = std::cos(p.theta_rad), s0 = std::sin(p.theta_rad);
  const double c1 = std::cos(theta1), s1 = std::sin(theta1);
  double dx, dy;  // the axle's displacement
  if (std::abs(dtheta) < 1e-9) {
    const double cm = std::cos(p.theta_rad + 0.5 * dtheta), sm = std::sin(p.theta_rad + 0.5 * dtheta);
    dx = u.v_mps * dt_s * cm;
    dy = u.v_mps * dt_s * sm;
  } else {
    const double radius = u.v_mps / u.omega_radps;
    dx = radius * (s1 - s0);
    dy = radius * (c0 - c1);
  }
  if (lateral_mps != 0.0) {
    const double mid = p.theta_rad + 0.5 * dtheta;
    dx -= lateral_mps * dt_s * std::sin(mid);
    dy += lateral_mps * dt_s * std::cos(mid);
  }
  return PointPose{p.x_m + dx + lookahead_m * (c1 - c0), p.y_m + dy + lookahead_m * (s1 - s0), theta1};
}

/// What the body does with one tick's wheel command under its response lag: the wheel speeds it
/// realizes on average over the tick (what moves it) and at the tick's end (rad/s).
struct RealizedWheels {
  WheelSpeeds mean;
  WheelSpeeds end;
};

/// One tick's factors of the body's first-order response (wheel_response, wheel_lead): per mode
/// (the wheels' half sum, the speed, and half difference, the turn rate) exp(-T / tau), and beta =
/// (tau / T)(1 - exp(-T / tau)), the mean over the tick being s + (x0 - s) beta. All 0 without lag.
struct WheelResponseFactors {
  double speed_decay{0.0}, speed_beta{0.0};
  double turn_decay{0.0}, turn_beta{0.0};
  [[nodiscard]] bool none() const { return speed_beta == 0.0 && turn_beta == 0.0; }
};

/// The factors of g's speed_lag_s and turn_lag_s over a tick of period_s (a lag of 0, or not
/// positive, responds at once).
inline WheelResponseFactors wheel_response_factors(const DriveGeometry& g, double period_s) {
  WheelResponseFactors f;
  if (!(period_s > 0.0)) return f;
  if (g.speed_lag_s > 0.0) {
    f.speed_decay = std::exp(-period_s / g.speed_lag_s);
    f.speed_beta = g.speed_lag_s / period_s * (1.0 - f.speed_decay);
  }
  if (g.turn_lag_s > 0.0) {
    f.turn_decay = std::exp(-period_s / g.turn_lag_s);
    f.turn_beta = g.turn_lag_s / period_s * (1.0 - f.turn_decay);
  }
  return f;
}

/// The wheel speeds (rad/s) the body realizes over a tick when `sent` is held from `start` (the
/// realized speeds at the end of the previous tick): their half sum follows the command with
/// factors f's speed lag, their half difference with its turn lag, each a first-order lag.
/// Without lags, mean = end = sent.
inline RealizedWheels wheel_response(const WheelSpeeds& start, const WheelSpeeds& sent, const WheelResponseFactors& f) {
  if (f.none()) return {sent, sent};
  const double s0 = 0.5 * (start.left_radps + start.right_radps), d0 = 0.5 * (start.right_radps - start.left_radps);
  const double s1 = 0.5 * (sent.left_radps + sent.right_radps), d1 = 0.5 * (sent.right_radps - sent.left_radps);
  const double s_end = s1 + (s0 - s1) * f.speed_decay, d_end = d1 + (d0 - d1) * f.turn_decay;
  const double s_mean = s1 + (s0 - s1) * f.speed_beta, d_mean = d1 + (d0 - d1) * f.turn_beta;
  return {WheelSpeeds{s_mean - d_mean, s_mean + d_mean}, WheelSpeeds{s_end - d_end, s_end + d_end}};
}

/// The wheel command (rad/s) whose wheel_response from `start` has the mean `wanted` over the
/// tick: the lead that cancels the body's lag. Without lags, `wanted` itself.
inline WheelSpeeds wheel_lead(const WheelSpeeds& start, const WheelSpeeds& wanted, const WheelResponseFactors& f) {
  if (f.none()) return wanted;
  const double s0 = 0.5 * (start.left_radps + start.right_radps), d0 = 0.5 * (start.right_radps - start.left_radps);
  const double sw = 0.5 * (wanted.left_radps + wanted.right_radps), dw = 0.5 * (wanted.right_radps - wanted.left_radps);
  const double s1 = (sw - f.speed_beta * s0) / (1.0 - f.speed_beta), d1 = (dw - f.turn_beta * d0) / (1.0 - f.turn_beta);
  return WheelSpeeds{s1 - d1, s1 + d1};
}

/// An angle wrapped to (-pi, pi] (rad).
inline double wrap_angle(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

}  // namespace hybridnav::controller
