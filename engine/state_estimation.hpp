#pragma once
// The sense step's estimation layer (scenario section `estimation`, docs/estimation.md): per robot,
// the pose filter between the measurement and the controller and the online wheel calibration
// between the controller's (v, w) and the wheels (controller/pose_filter.hpp,
// controller/wheel_calibration.hpp). The run calls, each tick:
//   estimate()  the sense step's estimator (engine/sense_stage.hpp): the raw (noisy, delayed)
//               poses in, the poses the controller reads out;
//   wheels()    when actuating: the wheel speeds a command of (v, w), or of nominal wheel speeds,
//               becomes (corrected with the calibration estimate, led against the body's
//               estimated response lag, within the wheel limit);
//   record()    the wheel speeds sent, for the filter's and the calibration's models (as the body
//               realizes them under the estimated lag, when calibrating).
// Its figures (innovation, estimate errors, calibration estimates and their errors against the
// true bodies, which only the simulator knows) go to timeseries.csv.

#include "controller/pose_filter.hpp"
#include "controller/wheel_calibration.hpp"
#include "engine/sense_stage.hpp"
#include "worlds/scenario.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace hybridnav::engine {

/// Whether a scenario asks for a pose filter or an online calibration.
[[nodiscard]] bool estimation_enabled(const worlds::Scenario& s);

/// The timeseries.csv columns of the estimation (empty when none): filter_innovation_max_m,
/// filter_error_max_m, measurement_error_max_m (filter); per robot i wheel_radius_left_m_i,
/// wheel_radius_right_m_i, axle_length_m_i, calibration_error_i, then calibration_error_max, then per robot
/// lateral_slip_s_i (the side slip's estimate, s), then per robot speed_lag_s_i and turn_lag_s_i (the
/// response lags' estimates, s).
[[nodiscard]] std::vector<std::string> estimation_columns(const worlds::Scenario& s);

/// The filter and the calibration of every robot of a physics run.
class StateEstimation final : public PoseEstimator {
 public:
  /// truth: each robot's actual geometry (for the logged errors only; the estimators never see it).
  StateEstimation(const worlds::Scenario& s, std::vector<controller::DriveGeometry> truth);

  bool filtering() const { return filter_; }
  bool calibrating() const { return calibrate_; }

  /// At tick input.tick: the raw measurement in positions (P, x y per robot, m) and headings (rad),
  /// taken noise.delay_ticks ticks ago, updates the calibration and the filter; positions and
  /// headings (what the controller reads) become the filter's estimates (unchanged without one).
  void estimate(const SenseInput& input, std::span<double> positions, std::span<double> headings) override;

  /// The wheel speeds (rad/s) that make robot i's (v, w): the nominal conversion without a
  /// calibration, else the estimate's, led so that the body's mean over the tick is that under
  /// the estimated response lag, and scaled within the wheel limit.
  [[nodiscard]] controller::WheelSpeeds wheels(std::size_t i, const controller::UnicycleCommand& u) const;

  /// Records the wheel speeds (rad/s) sent to robot i at tick `tick` (before the motors' noise and clip).
  void record(std::uint64_t tick, std::size_t i, const controller::WheelSpeeds& sent);

  /// The row values of estimation_columns: true P (x y per robot, m) and headings at the row's tick.
  void log_values(std::span<const double> true_positions, std::span<double> out) const;
  std::size_t log_size() const { return log_size_; }

  /// Robot i's current calibration estimate (the nominal geometry without a calibration).
  [[nodiscard]] controller::DriveGeometry geometry(std::size_t i) const;

 private:
  bool filter_{false}, calibrate_{false};
  std::size_t n_{0}, log_size_{0};
  std::uint64_t delay_{0};
  std::vector<controller::PoseFilterModel> filter_models_;
  std::vector<controller::PoseFilterState> filters_;
  std::vector<controller::WheelCalibrationModel> calibration_models_;
  std::vector<controller::WheelCalibrationState> calibrations_;
  std::vector<controller::DriveGeometry> nominal_, truth_;
  std::vector<controller::DriveGeometry> geometry_;  // the calibration's estimate of this tick
  std::vector<controller::WheelSpeeds> realized_;  // the wheels at the end of the last tick, as the lag model has them
  std::vector<controller::WheelResponseFactors> response_;  // the lag's factors of this tick's estimate
  std::vector<double> raw_positions_;  // the last raw measurement (m), for the logged measurement error
  std::vector<double> estimates_;      // the last estimates of P (m)
};

}  // namespace hybridnav::engine
