#pragma once
// Online wheel calibration for one robot: recursive least squares, with a forgetting factor, of
// the effective left and right wheel radii and the axle length, and of the axle's side slip on a
// curve (v_lat = -k v w: the centripetal force m v w is carried by the wheels' lateral creep), from
// the measured pose increments over a sliding window against the wheel speeds commanded in it. Over
// a window of M ticks (measured poses z_{m-M}, z_m; the axle midpoint a = P - L (cos theta, sin theta)):
//   theta_m - theta_{m-M} = (rR / b) sum T wR - (rL / b) sum T wL            (exact)
//   a_m - a_{m-M}         = rL sum T wL e_j / 2 + rR sum T wR e_j / 2        (e_j: the mid-tick heading
//                           - k sum T v_j w_j n_j                             direction, the chord factor;
//                                                                             n_j its left normal)
// so three linear regressions: [rL, rR] from the two translation rows less the slip, [rL / b, rR / b]
// from the rotation row, and b = (rL + rR) / (rL / b + rR / b); k from the translation rows'
// residual, with (v_j, w_j) from the wheels sent on the current estimate. The wheels of a tick are
// those the body realizes (wheel_response of the sent ones under the estimated lags, given by the
// caller); the lags themselves from what a wrong lag leaves over a window (a first-order lag
// keeps int w = int w_sent - tau (w_end - w_start)): the turn lag jointly with [rL / b, rR / b] on
// the regressor -(w_m - w_{m-M}), the speed lag jointly with [rL, rR] on
// -([v e]_m - [v e]_{m-M}) + sum T v_j w_j n_j (zero at a constant speed, so that it does not take
// up the side slip); they start from the nominal drive's. A window ends at every new measurement, so consecutive
// samples share no measurement. Samples with under min_travel_m of wheel travel are skipped (a robot at rest says
// nothing), so are those whose residual exceeds gate_sigmas standard deviations of its prediction (a push, a
// collision), and a window whose command changed is trusted less (the wheels lag it); the covariance's trace never
// exceeds the initial one (no wind-up while a direction is not excited), and the fusion keeps the nominal values as a
// weak prior (initial_sigma_fraction), so that a direction no motion has excited stays near them.
// corrected_wheel_speeds turns the controller's (v, w) into wheel speeds with the estimate, never beyond the wheel
// limit.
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
  /// The axle's side slip v_lat = -k v w (DriveGeometry::lateral_slip_s): its starting
  /// uncertainty (s, 1 sigma; it starts at 0), its forgetting factor per tick (a property of the
  /// robot and the floor: a longer memory than the radii's) and its largest value (s).
  double slip_initial_sigma_s{0.05};
  double slip_forgetting{0.9999};
  double slip_max_s{0.2};
  /// The body's response lags (DriveGeometry::speed_lag_s, turn_lag_s): their starting
  /// uncertainty (s, 1 sigma; they start at nominal's), forgetting factor per tick and largest value (s).
  double lag_initial_sigma_s{0.05};
  double lag_forgetting{0.9999};
  double lag_max_s{0.1};
};

/// One tick's wheels as the calibration regresses on them (rad/s): the mean the body realizes over
/// the tick and the speeds at its end (both the sent ones when the body has no lag).
struct CalibrationWheels {
  WheelSpeeds mean;
  WheelSpeeds end;
};

/// One measured tick of the window: the axle, the unwrapped heading and prefix sums of the regressors.
struct CalibrationRecord {
  double axle_x_m{0.0}, axle_y_m{0.0}, theta_rad{0.0};
  double turn_left{0.0}, turn_right{0.0};        ///< sum T w (rad of wheel rotation)
  double along_x_left{0.0}, along_x_right{0.0};  ///< sum T w e_x / 2 (rad)
  double along_y_left{0.0}, along_y_right{0.0};  ///< sum T w e_y / 2 (rad)
  double lateral_x{0.0}, lateral_y{0.0};         ///< sum T v w n (m/s; n the mid-tick left axis)
  WheelSpeeds last;  ///< the realized wheels at the end of the tick before (rad/s; 0 at the start)
};

/// The calibration's state.
struct WheelCalibrationState {
  Eigen::Vector2d radii{0.016, 0.016};                             ///< [rL, rR] (m)
  Eigen::Matrix3d radii_covariance{Eigen::Matrix3d::Identity()};   ///< of [rL, rR, speed_lag]
  Eigen::Vector2d ratios{0.15, 0.15};                              ///< [rL / b, rR / b]
  Eigen::Matrix3d ratios_covariance{Eigen::Matrix3d::Identity()};  ///< of [rL / b, rR / b, turn_lag]
  double slip{0.0};                                                ///< k of v_lat = -k v w (s)
  double slip_variance{0.0025};                                    ///< (s^2)
  double speed_lag{0.0};                                           ///< DriveGeometry::speed_lag_s (s)
  double turn_lag{0.0};                                            ///< DriveGeometry::turn_lag_s (s)
  std::vector<CalibrationRecord> records;                          ///< ring: measured tick j at j % size (window + 1)
  std::vector<CalibrationWheels> commands;  ///< ring: the wheels of tick j at j % size (delay + 2)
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

/// Records the wheel speeds (rad/s) sent at tick `tick`, for a body without lag.
void wheel_calibration_record_command(WheelCalibrationState& state, std::uint64_t tick, const WheelSpeeds& sent);

/// Records tick `tick`'s wheels as the body realizes them (rad/s; wheel_response of the sent ones
/// under the current estimate's lags).
void wheel_calibration_record_command(WheelCalibrationState& state, std::uint64_t tick,
                                      const CalibrationWheels& realized);

/// The current estimate (m), each value kept within [0.5, 1.5] x nominal.
[[nodiscard]] DriveGeometry calibration_estimate(const WheelCalibrationModel& model,
                                                 const WheelCalibrationState& state);

/// Wheel speeds (rad/s) that make (v, w) on a drive of geometry g; when a wheel would exceed
/// limit_radps both are scaled by one factor (the turn radius kept) so that it is exactly at it.
[[nodiscard]] WheelSpeeds corrected_wheel_speeds(const UnicycleCommand& u, const DriveGeometry& g, double limit_radps);

/// w itself, or, when a wheel exceeds limit_radps, both scaled by one factor so that it is exactly at it (rad/s).
[[nodiscard]] WheelSpeeds within_wheel_limit(WheelSpeeds w, double limit_radps);

}  // namespace hybridnav::controller
