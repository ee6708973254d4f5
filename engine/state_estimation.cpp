#include "engine/state_estimation.hpp"

#include <algorithm>
#include <cmath>

namespace hybridnav::engine {

using EstimationSettings = worlds::EstimationSettings;

bool estimation_enabled(const worlds::Scenario& s) {
  return s.estimation.pose_filter != EstimationSettings::PoseFilter::None ||
         s.estimation.wheel_calibration != EstimationSettings::WheelCalibration::None;
}

std::vector<std::string> estimation_columns(const worlds::Scenario& s) {
  std::vector<std::string> cols;
  if (s.estimation.pose_filter != EstimationSettings::PoseFilter::None) {
    cols.insert(cols.end(), {"filter_innovation_max_m", "filter_error_max_m", "measurement_error_max_m"});
  }
  if (s.estimation.wheel_calibration != EstimationSettings::WheelCalibration::None) {
    for (std::size_t i = 1; i <= s.robots.size(); ++i) {
      const std::string r = std::to_string(i);
      cols.insert(cols.end(), {"wheel_radius_left_m_" + r, "wheel_radius_right_m_" + r, "axle_length_m_" + r,
                               "calibration_error_" + r});
    }
    cols.push_back("calibration_error_max");
    for (std::size_t i = 1; i <= s.robots.size(); ++i) cols.push_back("lateral_slip_s_" + std::to_string(i));
    for (std::size_t i = 1; i <= s.robots.size(); ++i) {
      cols.insert(cols.end(), {"speed_lag_s_" + std::to_string(i), "turn_lag_s_" + std::to_string(i)});
    }
  }
  return cols;
}

StateEstimation::StateEstimation(const worlds::Scenario& s, std::vector<controller::DriveGeometry> truth)
    : filter_(s.estimation.pose_filter != EstimationSettings::PoseFilter::None),
      calibrate_(s.estimation.wheel_calibration != EstimationSettings::WheelCalibration::None),
      n_(s.robots.size()),
      log_size_(estimation_columns(s).size()),
      delay_(static_cast<std::uint64_t>(std::max(0, s.noise.sensing.delay_ticks))),
      truth_(std::move(truth)),
      raw_positions_(2 * n_),
      estimates_(2 * n_) {
  const EstimationSettings& e = s.estimation;
  const worlds::NoiseSettings& noise = s.noise;
  const double sigma_m = e.measurement_sigma_m.value_or(noise.sensing.pose_sigma_m);
  const double sigma_rad = e.measurement_heading_sigma_rad.value_or(noise.sensing.heading_sigma_rad);
  const double fraction = e.process_wheel_fraction.value_or(
      std::max(0.02, std::sqrt(noise.actuation.wheel_gain_sigma * noise.actuation.wheel_gain_sigma +
                               noise.calibration.wheel_radius_sigma * noise.calibration.wheel_radius_sigma +
                               noise.calibration.axle_length_sigma * noise.calibration.axle_length_sigma)));
  const double T = s.timing.control_period_s;
  for (std::size_t i = 0; i < n_; ++i) {
    const worlds::ScenarioRobot& r = s.robots[i];
    const controller::DriveGeometry nominal{r.body.wheel_radius_m, r.body.wheel_radius_m, r.body.axle_length_m};
    nominal_.push_back(nominal);
    if (filter_) {
      controller::PoseFilterModel m;
      m.period_s = T;
      m.lookahead_m = r.lookahead_m;
      m.wheel_speed_max_radps = r.body.wheel_speed_max_radps;
      m.delay_ticks = noise.sensing.delay_ticks;
      m.position_sigma_m = sigma_m;
      m.heading_sigma_rad = sigma_rad;
      m.wheel_speed_fraction = fraction;
      m.wheel_speed_sigma_mps = 0.001 + r.body.wheel_radius_m * noise.actuation.wheel_bias_sigma_radps;
      m.position_walk_m_per_sqrts = e.process_position_walk_m_per_sqrts;
      m.heading_walk_rad_per_sqrts = e.process_heading_walk_rad_per_sqrts;
      filter_models_.push_back(m);
    }
    if (calibrate_) {
      controller::WheelCalibrationModel m;
      m.period_s = T;
      m.lookahead_m = r.lookahead_m;
      m.nominal = nominal;
      m.nominal.speed_lag_s = e.calibration_initial_speed_lag_s;
      m.nominal.turn_lag_s = e.calibration_initial_turn_lag_s;
      m.wheel_speed_max_radps = r.body.wheel_speed_max_radps;
      m.delay_ticks = noise.sensing.delay_ticks;
      m.window_ticks = std::max(1, static_cast<int>(std::lround(e.calibration_window_s / T)));
      m.forgetting = e.calibration_forgetting;
      m.position_sigma_m = sigma_m;
      m.heading_sigma_rad = sigma_rad;
      calibrations_.push_back(controller::make_wheel_calibration_state(m));
      calibration_models_.push_back(m);
    }
  }
  if (truth_.size() != n_) truth_ = nominal_;
  geometry_ = nominal_;
  realized_.assign(n_, controller::WheelSpeeds{});
  response_.assign(n_, controller::WheelResponseFactors{});
  filters_.reserve(n_);
}

controller::DriveGeometry StateEstimation::geometry(std::size_t i) const { return geometry_[i]; }

void StateEstimation::estimate(const SenseInput& in, std::span<double> positions, std::span<double> headings) {
  const std::uint64_t tick = in.tick;
  const std::uint64_t measured_tick = tick > delay_ ? tick - delay_ : 0;
  std::copy(positions.begin(), positions.end(), raw_positions_.begin());
  for (std::size_t i = 0; i < n_; ++i) {
    const controller::PointPose z{positions[2 * i], positions[2 * i + 1], headings[i]};
    if (calibrate_) {
      controller::wheel_calibration_update(calibration_models_[i], calibrations_[i], measured_tick, z);
      geometry_[i] = controller::calibration_estimate(calibration_models_[i], calibrations_[i]);
      response_[i] = controller::wheel_response_factors(geometry_[i], calibration_models_[i].period_s);
    }
    controller::PointPose out = z;
    if (filter_) {
      if (filters_.size() <= i) filters_.push_back(controller::make_pose_filter_state(filter_models_[i], z));
      controller::pose_filter_update(filter_models_[i], geometry_[i], filters_[i], tick, measured_tick, z);
      out = filters_[i].estimate;
    }
    positions[2 * i] = estimates_[2 * i] = out.x_m;
    positions[2 * i + 1] = estimates_[2 * i + 1] = out.y_m;
    headings[i] = out.theta_rad;
  }
}

controller::WheelSpeeds StateEstimation::wheels(std::size_t i, const controller::UnicycleCommand& u) const {
  const controller::DriveGeometry& n = nominal_[i];
  if (!calibrate_) return controller::wheel_speeds(u, n.left_wheel_radius_m, n.axle_length_m);
  const controller::WheelCalibrationModel& m = calibration_models_[i];
  const controller::DriveGeometry& g = geometry_[i];
  const controller::WheelSpeeds wanted =
      controller::corrected_wheel_speeds(controller::slip_compensated(u, g, m.lookahead_m), g, m.wheel_speed_max_radps);
  if (response_[i].none()) return wanted;
  return controller::within_wheel_limit(controller::wheel_lead(realized_[i], wanted, response_[i]),
                                        m.wheel_speed_max_radps);
}

void StateEstimation::record(std::uint64_t tick, std::size_t i, const controller::WheelSpeeds& sent) {
  if (!calibrate_) {
    if (filter_ && i < filters_.size()) controller::pose_filter_record_command(filters_[i], tick, sent);
    return;
  }
  // The motors clip what is sent; the body realizes that through its lag (as the estimate has it).
  const controller::WheelCalibrationModel& m = calibration_models_[i];
  const controller::RealizedWheels r =
      controller::wheel_response(realized_[i], controller::clip_wheels(sent, m.wheel_speed_max_radps), response_[i]);
  realized_[i] = r.end;
  if (filter_ && i < filters_.size()) controller::pose_filter_record_command(filters_[i], tick, r.mean);
  controller::wheel_calibration_record_command(calibrations_[i], tick, controller::CalibrationWheels{r.mean, r.end});
}

void StateEstimation::log_values(std::span<const double> p, std::span<double> out) const {
  std::size_t k = 0;
  if (filter_) {
    double innovation = 0.0, error = 0.0, raw = 0.0;
    for (std::size_t i = 0; i < n_ && i < filters_.size(); ++i) {
      innovation = std::max(innovation, filters_[i].innovation_m);
      error = std::max(error, std::hypot(estimates_[2 * i] - p[2 * i], estimates_[2 * i + 1] - p[2 * i + 1]));
      raw = std::max(raw, std::hypot(raw_positions_[2 * i] - p[2 * i], raw_positions_[2 * i + 1] - p[2 * i + 1]));
    }
    out[k++] = innovation;
    out[k++] = error;
    out[k++] = raw;
  }
  if (calibrate_) {
    double worst = 0.0;
    for (std::size_t i = 0; i < n_; ++i) {
      const controller::DriveGeometry& g = geometry_[i];
      const controller::DriveGeometry& t = truth_[i];
      const double e = std::max({std::abs(g.left_wheel_radius_m / t.left_wheel_radius_m - 1.0),
                                 std::abs(g.right_wheel_radius_m / t.right_wheel_radius_m - 1.0),
                                 std::abs(g.axle_length_m / t.axle_length_m - 1.0)});
      out[k++] = g.left_wheel_radius_m;
      out[k++] = g.right_wheel_radius_m;
      out[k++] = g.axle_length_m;
      out[k++] = e;
      worst = std::max(worst, e);
    }
    out[k++] = worst;
    for (std::size_t i = 0; i < n_; ++i) out[k++] = geometry_[i].lateral_slip_s;
    for (std::size_t i = 0; i < n_; ++i) {
      out[k++] = geometry_[i].speed_lag_s;
      out[k++] = geometry_[i].turn_lag_s;
    }
  }
}

}  // namespace hybridnav::engine
