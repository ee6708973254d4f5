#include "controller/pose_filter.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace hybridnav::controller {

namespace {

constexpr double kMinSigma = 1e-6;  // measurement sigmas are floored here (m, rad): S stays invertible

Eigen::Matrix3d measurement_covariance(const PoseFilterModel& m) {
  const double sp = std::max(m.position_sigma_m, kMinSigma);
  const double sh = std::max(m.heading_sigma_rad, kMinSigma);
  return Eigen::Vector3d(sp * sp, sp * sp, sh * sh).asDiagonal();
}

const WheelSpeeds& command_at(const PoseFilterState& s, std::uint64_t tick) {
  return s.commands[tick % s.commands.size()];
}

// The mean through one tick under the wheels sent then.
PointPose predict_mean(const PoseFilterModel& m, const DriveGeometry& g, const PointPose& p, const WheelSpeeds& sent) {
  return advance_point_pose(p, drive_motion(clip_wheels(sent, m.wheel_speed_max_radps), g), m.lookahead_m, m.period_s);
}

// The mean and covariance through one tick (first order: F the Jacobian of the arc in the pose,
// G that in the two rim speeds).
void predict(const PoseFilterModel& m, const DriveGeometry& g, PointPose& p, Eigen::Matrix3d& P,
             const WheelSpeeds& sent) {
  const WheelSpeeds w = clip_wheels(sent, m.wheel_speed_max_radps);
  const PointPose next = advance_point_pose(p, drive_motion(w, g), m.lookahead_m, m.period_s);
  const double dx = next.x_m - p.x_m, dy = next.y_m - p.y_m;
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 2) = -dy;
  F(1, 2) = dx;
  const double T = m.period_s, L = m.lookahead_m, b = g.axle_length_m;
  const double tm = 0.5 * (p.theta_rad + next.theta_rad);
  const double c = std::cos(tm), s = std::sin(tm);
  Eigen::Matrix<double, 3, 2> G;  // d(pose) / d(rim speeds left, right)
  G << T * (0.5 * c + L * s / b), T * (0.5 * c - L * s / b), T * (0.5 * s - L * c / b), T * (0.5 * s + L * c / b),
      -T / b, T / b;
  const double sl = m.wheel_speed_fraction * std::abs(g.left_wheel_radius_m * w.left_radps) + m.wheel_speed_sigma_mps;
  const double sr = m.wheel_speed_fraction * std::abs(g.right_wheel_radius_m * w.right_radps) + m.wheel_speed_sigma_mps;
  const double qp = m.position_walk_m_per_sqrts * m.position_walk_m_per_sqrts * T;
  const double qh = m.heading_walk_rad_per_sqrts * m.heading_walk_rad_per_sqrts * T;
  P = F * P * F.transpose() + G * Eigen::Vector2d(sl * sl, sr * sr).asDiagonal() * G.transpose();
  P(0, 0) += qp;
  P(1, 1) += qp;
  P(2, 2) += qh;
  p = next;
}

}  // namespace

PoseFilterState make_pose_filter_state(const PoseFilterModel& model, const PointPose& first) {
  PoseFilterState s;
  s.lagged = first;
  s.covariance = measurement_covariance(model);
  s.lagged_tick = 0;
  s.commands.assign(static_cast<std::size_t>(std::max(model.delay_ticks, 0)) + 1, WheelSpeeds{});
  s.estimate = first;
  s.updates = 1;
  return s;
}

void pose_filter_update(const PoseFilterModel& m, const DriveGeometry& g, PoseFilterState& s, std::uint64_t tick,
                        std::uint64_t measured_tick, const PointPose& z) {
  if (measured_tick > s.lagged_tick) {
    // Predict the lagged estimate to the measurement's tick (one tick when measurements come every tick).
    for (std::uint64_t j = s.lagged_tick; j < measured_tick; ++j)
      predict(m, g, s.lagged, s.covariance, command_at(s, j));
    s.lagged_tick = measured_tick;
    // Update with H = I (theta's innovation wrapped), Joseph form.
    const Eigen::Matrix3d R = measurement_covariance(m);
    const Eigen::Vector3d y(z.x_m - s.lagged.x_m, z.y_m - s.lagged.y_m, wrap_angle(z.theta_rad - s.lagged.theta_rad));
    const Eigen::Matrix3d K = s.covariance * (s.covariance + R).inverse();
    const Eigen::Vector3d dx = K * y;
    s.lagged.x_m += dx(0);
    s.lagged.y_m += dx(1);
    s.lagged.theta_rad = wrap_angle(s.lagged.theta_rad + dx(2));
    const Eigen::Matrix3d I_K = Eigen::Matrix3d::Identity() - K;
    s.covariance = I_K * s.covariance * I_K.transpose() + K * R * K.transpose();
    s.innovation_m = std::hypot(y(0), y(1));
    s.innovation_rad = y(2);
    ++s.updates;
  }
  // The current tick: the lagged estimate through the commands sent since (the mean only).
  PointPose p = s.lagged;
  for (std::uint64_t j = s.lagged_tick; j < tick; ++j) p = predict_mean(m, g, p, command_at(s, j));
  p.theta_rad = wrap_angle(p.theta_rad);
  s.estimate = p;
}

void pose_filter_record_command(PoseFilterState& s, std::uint64_t tick, const WheelSpeeds& sent) {
  s.commands[tick % s.commands.size()] = sent;
}

}  // namespace hybridnav::controller
