#include "engine/time_series_log.hpp"

#include "controller/boundary_shape.hpp"
#include "engine/state_estimation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace hybridnav::engine {

namespace {

bool has_distance_obstacle(const worlds::Scenario& s) {
  return std::any_of(s.obstacles.begin(), s.obstacles.end(), [](const auto& o) {
    return controller::classify_boundary(o.boundary.polynomial).kind != controller::BoundaryShape::Kind::General;
  });
}

// Whether the run has target rows (a verdict), as RunMetrics::has_targets says.
bool has_target_rows(const worlds::Scenario&, const controller::Controller& c) { return c.model().s > 0; }

// A finite value for the CSV: overflowing magnitudes are clamped to +-1e300.
double clamped(double v) {
  if (std::isnan(v)) return 0.0;
  return std::clamp(v, -1e300, 1e300);
}

}  // namespace

std::vector<std::string> time_series_columns(const worlds::Scenario& s, const controller::Controller& c, RunMode mode) {
  std::vector<std::string> cols{"t_s", "V", "log10_b"};
  if (has_target_rows(s, c)) cols.insert(cols.end(), {"target_distance_m", "target_robot"});
  const bool hybrid = c.type() == controller::ControllerType::Hybrid;
  if (hybrid) {
    cols.insert(cols.end(), {"gamma1", "gamma2"});
    const std::size_t k_size = c.initial_state().k.size();
    for (std::size_t j = 2; j < k_size; ++j) cols.push_back("chi_" + std::to_string(j - 1));
    cols.push_back("jump_margin");
  }
  if (s.robots.size() >= 2) cols.insert(cols.end(), {"min_pair_distance_m", "min_pair"});
  if (has_distance_obstacle(s)) cols.insert(cols.end(), {"min_obstacle_clearance_m", "min_obstacle"});
  if (mode == RunMode::Physics) cols.insert(cols.end(), {"saturation_fraction", "slip_mean_mps", "slip_max_mps"});
  if (!hybrid) cols.insert(cols.end(), {"active_constraints", "safety_status", "solver_iterations"});
  if (mode == RunMode::Physics) {
    const std::vector<std::string> e = estimation_columns(s);
    cols.insert(cols.end(), e.begin(), e.end());
  }
  return cols;
}

TimeSeriesLog::TimeSeriesLog(const worlds::Scenario& s, const controller::Controller& c, RunMode mode,
                             const std::filesystem::path& path, NumericTable* capture)
    : s_(s),
      controller_(c),
      mode_(mode),
      hybrid_(c.type() == controller::ControllerType::Hybrid),
      pairs_(s.robots.size() >= 2),
      targets_(has_target_rows(s, c)),
      clearance_(has_distance_obstacle(s)),
      csv_(path, time_series_columns(s, c, mode), capture) {}

TimeSeriesLog::TimeSeriesLog(const worlds::Scenario& s, const controller::Controller& c, RunMode mode,
                             std::string& text)
    : s_(s),
      controller_(c),
      mode_(mode),
      hybrid_(c.type() == controller::ControllerType::Hybrid),
      pairs_(s.robots.size() >= 2),
      targets_(has_target_rows(s, c)),
      clearance_(has_distance_obstacle(s)),
      csv_(text, time_series_columns(s, c, mode)) {}

void TimeSeriesLog::write_row(const TimeSeriesSample& sample, RunMetrics& metrics, std::span<const double> positions,
                              const WheelTotals* wheels) {
  const ObservationWindow w = metrics.window().observations > 0 ? metrics.window() : metrics.measure(positions);
  csv_.add(sample.t_s).add(clamped(sample.V));
  csv_.add(sample.field ? clamped(sample.field->log_b / std::numbers::ln10) : 0.0);
  if (targets_) {
    std::size_t robot = 0;
    const double d = metrics.measure_target_distance(positions, robot);
    csv_.add(d).add(robot + 1);
  }
  if (hybrid_) {
    for (double k : sample.k) csv_.add(k);
    double margin = 0.0;
    if (sample.field != nullptr && !sample.k.empty()) {
      const double scaled = controller::jump_margin(controller_.model(), *sample.field, sample.k);
      // l + mu rho = scaled * exp(l_log_scale), computed in logs so that huge scales do not overflow.
      margin = scaled == 0.0
                   ? 0.0
                   : std::copysign(std::exp(std::min(700.0, std::log(std::abs(scaled)) + sample.field->l_log_scale)),
                                   scaled);
    }
    csv_.add(clamped(margin));
  }
  if (pairs_) {
    csv_.add(w.min_pair_distance_m).add(std::to_string(w.pair_a + 1) + "-" + std::to_string(w.pair_b + 1));
  }
  if (clearance_) {
    csv_.add(w.min_clearance_m).add(std::string_view(s_.obstacles[w.obstacle].name));
  }
  if (mode_ == RunMode::Physics) {
    const WheelTotals now = wheels ? *wheels : WheelTotals{};
    const std::uint64_t commands = now.wheel_commands - last_.wheel_commands;
    const std::uint64_t samples = now.slip_samples - last_.slip_samples;
    csv_.add(commands ? static_cast<double>(now.clipped_wheels - last_.clipped_wheels) / static_cast<double>(commands)
                      : 0.0);
    csv_.add(samples ? (now.slip_sum_mps - last_.slip_sum_mps) / static_cast<double>(samples) : 0.0);
    csv_.add(samples ? now.slip_max_mps : 0.0);
    last_ = now;
  }
  if (!hybrid_) {
    const controller::ControllerCommand* cmd = sample.command;
    csv_.add(cmd ? cmd->active_constraints : std::size_t{0});
    csv_.add(controller::to_string(cmd ? cmd->safety : controller::SafetyStatus::NotUsed));
    csv_.add(static_cast<std::size_t>(cmd ? cmd->solver_iterations : 0U));
  }
  if (mode_ == RunMode::Physics) {
    for (double v : sample.estimation) csv_.add(clamped(v));
  }
  csv_.end_row();
  metrics.reset_window();
}

}  // namespace hybridnav::engine
