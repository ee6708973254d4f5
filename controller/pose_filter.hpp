#pragma once
// A pose filter for one robot: an extended Kalman filter on the pose of P (x, y, theta), predicted
// with the unicycle's exact arc under the wheel speeds commanded each tick (clipped at the wheel
// limit, turned into (v, w) with the drive geometry the caller believes), updated with each
// measured pose (H = I). A measurement taken delay_ticks ticks ago updates the filter at the tick
// it was taken; the estimate of the current tick is that update predicted through the commands
// sent since (the last delay_ticks of them, kept in the state).
//
// A const model (PoseFilterModel) plus a copyable state (PoseFilterState); pose_filter_update and
// pose_filter_record_command are the steps. No allocation after make_pose_filter_state.

#include "controller/drive_odometry.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace hybridnav::controller {

/// The filter's model of one robot and its sensor (all standard deviations, 1 sigma).
struct PoseFilterModel {
  double period_s{0.033};                    ///< control period (s)
  double lookahead_m{0.03};                  ///< P is this far ahead of the axle (m)
  double wheel_speed_max_radps{12.5};        ///< the motors clip each wheel here (rad/s)
  int delay_ticks{0};                        ///< a measurement arrives this many ticks after it was taken
  double position_sigma_m{0.01};             ///< measurement noise per coordinate of P (m; floored at 1e-6)
  double heading_sigma_rad{0.0};             ///< measurement noise on theta (rad; floored at 1e-6)
  double wheel_speed_fraction{0.02};         ///< process noise: each rim speed is off by this fraction (1 sigma)...
  double wheel_speed_sigma_mps{0.001};       ///< ... plus this much (m/s), white over a tick
  double position_walk_m_per_sqrts{0.0005};  ///< process noise: a random walk of P (m / sqrt(s))
  double heading_walk_rad_per_sqrts{0.005};  ///< and of theta (rad / sqrt(s))
};

/// The filter's state: the estimate at the tick of the last measurement used (lagged), its
/// covariance, the commands sent since, and the estimate of the current tick.
struct PoseFilterState {
  PointPose lagged;                                         ///< estimate at lagged_tick, after its measurement
  Eigen::Matrix3d covariance{Eigen::Matrix3d::Identity()};  ///< of lagged (m^2, m rad, rad^2)
  std::uint64_t lagged_tick{0};
  std::vector<WheelSpeeds> commands;  ///< ring: the command sent at tick j sits at j % size
  PointPose estimate;                 ///< at the current tick (what the controller reads)
  double innovation_m{0.0};           ///< |z - predicted| of P at the last update (m)
  double innovation_rad{0.0};         ///< and of theta (rad, wrapped)
  std::uint64_t updates{0};           ///< measurements used
};

/// A filter started at the first measurement (taken at tick 0), with the measurement's covariance.
[[nodiscard]] PoseFilterState make_pose_filter_state(const PoseFilterModel& model, const PointPose& first);

/// One tick's estimate: at tick `tick`, the measurement z (P's pose, m and rad) taken at tick
/// measured_tick (tick - delay_ticks, or 0 before that) updates the lagged estimate when it is new
/// (predicted from the lagged tick with the commands sent then), and state.estimate becomes it
/// predicted through the commands sent since. geometry: the drive the commands are turned into
/// (v, w) with (the nominal one, or the online calibration's estimate).
void pose_filter_update(const PoseFilterModel& model, const DriveGeometry& geometry, PoseFilterState& state,
                        std::uint64_t tick, std::uint64_t measured_tick, const PointPose& z);

/// Records the wheel speeds (rad/s, before the motors' clip) sent at tick `tick`.
void pose_filter_record_command(PoseFilterState& state, std::uint64_t tick, const WheelSpeeds& sent);

}  // namespace hybridnav::controller
