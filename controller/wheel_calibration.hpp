#pragma once
// Online wheel calibration for one robot: recursive least squares, with a forgetting factor, of
// the effective left and right wheel radii and the axle length, from the measured pose increments
// over a sliding window against the wheel speeds commanded in it. Over a window of M ticks
// (measured poses z_{m-M}, z_m; the axle midpoint a = P - L (cos theta, sin theta)):
//   theta_m - theta_{m-M} = (rR / b) sum T wR - (rL / b) sum T wL            (exact)
//   a_m - a_{m-M}         = rL sum T wL e_j / 2 + rR sum T wR e_j / 2        (e_j: the mid-tick heading
//                                                                             direction, the chord factor)
// so two linear regressions: [rL, rR] from the two translation rows, [rL / b, rR / b] from the
// rotation row, and b = (rL + rR) / (rL / b + rR / b). A window ends at every new measurement, so
// consecutive samples share no measurement. Samples with under min_travel_m of wheel travel are
// skipped (a robot at rest says nothing), so are those whose residual exceeds gate_sigmas standard
// deviations of its prediction (a push, a collision), and a window whose command changed is
// trusted less (the wheels lag it); the covariance's trace never exceeds the initial one (no
// wind-up while a direction is not excited), and the fusion keeps the nominal values as a weak
// prior (initial_sigma_fraction), so that a direction no motion has excited stays near them. corrected_wheel_speeds
// turns the controller's (v, w) into wheel speeds with the estimate, never beyond the wheel limit.
//
// A const model plus a copyable state; the steps allocate nothing.

#include "controller/drive_odometry.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace hybridnav::controller {

/// The calibration's model of one robot and its sensor.
struct WheelCalibrationModel {
  double period_s{0.033};              ///< control period (s)
  double lookahead_m{0.03};            ///< P is this far ahead of the axle (m)
  DriveGeometry nominal;               ///< the starting values (the body's nominal radii and axle)
  double wheel_speed_max_radps{12.5};  ///< the wheel limit (rad/s)
  int delay_ticks{0};                  ///< measurement delay (ticks)
  int window_ticks{60};                ///< M: the increment window (ticks)
  double forgetting{0.999};            ///< lambda per tick, in (0, 1]: memory about 1 / (1 - lambda) ticks
  double position_sigma_m{0.01};       ///< measurement noise per coordinate of P (m)
  double heading_sigma_rad{0.0};       ///< measurement noise on theta (rad)
  double initial_sigma_fraction{0.1};  ///< the starting uncertainty of each parameter (fraction of nominal)
  double gate_sigmas{5.0};             ///< residuals beyond this many sigma are outliers
  double min_travel_m{0.01};           ///< least wheel travel in a window for a sample (m)
  /// The wheels' response time (s): a window whose command changes by dw is trusted less by
  /// lag r dw (the wheels' rotation lags a commanded change by about that; the robot starts at rest).
  double wheel_lag_s{0.1};
};

/// One measured tick of the window: the axle, the unwrapped heading and prefix sums of the regressors.
struct CalibrationRecord {
  double axle_x_m{0.0}, axle_y_m{0.0}, theta_rad{0.0};
  double turn_left{0.0}, turn_right{0.0};        ///< sum T w (rad of wheel rotation)
  double along_x_left{0.0}, along_x_right{0.0};  ///< sum T w e_x / 2 (rad)
  double along_y_left{0.0}, along_y_right{0.0};  ///< sum T w e_y / 2 (rad)
  WheelSpeeds last;                              ///< the command of the tick before (rad/s; 0 at the start)
};

/// The calibration's state.
struct WheelCalibrationState {
  Eigen::Vector2d radii{0.016, 0.016};  ///< [rL, rR] (m)
  Eigen::Matrix2d radii_covariance{Eigen::Matrix2d::Identity()};
  Eigen::Vector2d ratios{0.15, 0.15};  ///< [rL / b, rR / b]
  Eigen::Matrix2d ratios_covariance{Eigen::Matrix2d::Identity()};
  std::vector<CalibrationRecord> records;  ///< ring: measured tick j at j % size (window + 1)
  std::vector<WheelSpeeds> commands;       ///< ring: the wheels sent at tick j at j % size (delay + 2)
  std::uint64_t last_measured_tick{0};
  bool started{false};
  std::uint64_t samples{0};   ///< windows used
  std::uint64_t rejected{0};  ///< windows refused by the gate
};

/// A calibration at the nominal geometry, with no measurement yet.
[[nodiscard]] WheelCalibrationState make_wheel_calibration_state(const WheelCalibrationModel& model);

/// Feeds the measured pose z of P (m, rad) taken at tick measured_tick; a tick already seen is ignored.
void wheel_calibration_update(const WheelCalibrationModel& model, WheelCalibrationState& state,
                              std::uint64_t measured_tick, const PointPose& z);

/// Records the wheel speeds (rad/s) sent at tick `tick`.
void wheel_calibration_record_command(WheelCalibrationState& state, std::uint64_t tick, const WheelSpeeds& sent);

/// The current estimate (m), each value kept within [0.5, 1.5] x nominal.
[[nodiscard]] DriveGeometry calibration_estimate(const WheelCalibrationModel& model,
                                                 const WheelCalibrationState& state);

/// Wheel speeds (rad/s) that make (v, w) on a drive of geometry g; when a wheel would exceed
/// limit_radps both are scaled by one factor (the turn radius kept) so that it is exactly at it.
[[nodiscard]] WheelSpeeds corrected_wheel_speeds(const UnicycleCommand& u, const DriveGeometry& g, double limit_radps);

}  // namespace hybridnav::controller
