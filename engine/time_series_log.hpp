#pragma once
// timeseries.csv (docs/outputs.md): one row per output period (the same ticks or times as
// trajectory.csv) with what the run's summary only reports at the end: V, the target distance
// (the verdict in metres), log10 b, k (gamma1,
// gamma2, chi), the jump test's margin l + mu rho, the least pair distance and obstacle clearance
// since the previous row (so the least row equals summary.json's minimum), and per mode and
// controller the wheel saturation, the slip and the safety filter's active constraints and status.

#include "controller/controller.hpp"
#include "engine/run_metrics.hpp"
#include "engine/run_output.hpp"
#include "engine/run_summary.hpp"
#include "worlds/scenario.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace hybridnav::engine {

/// Wheel counters of a physics run up to now (running totals; the log takes differences).
struct WheelTotals {
  std::uint64_t clipped_wheels{0}, wheel_commands{0};
  double slip_sum_mps{0.0}, slip_max_mps{0.0};  ///< slip_max_mps: the largest since the previous row
  std::uint64_t slip_samples{0};
};

/// What one row reports of the controller at its time (all values at the row's time).
struct TimeSeriesSample {
  double t_s{0.0};
  double V{0.0};                                          ///< |p|^2 of the true state
  const controller::FieldEvaluation* field{nullptr};      ///< the controller's field (log b, l, rho)
  std::span<const double> k;                              ///< hybrid: (gamma1, gamma2, chi...) that flows
  const controller::ControllerCommand* command{nullptr};  ///< sampled and physics runs: the tick's command
  std::span<const double> estimation;  ///< physics with `estimation`: the values of estimation_columns
};

/// Writes timeseries.csv row by row.
class TimeSeriesLog {
 public:
  /// Columns for this scenario, controller and mode (see time_series_columns).
  /// Writes path (none when empty); capture, when given, also receives the rows (text columns as NaN).
  TimeSeriesLog(const worlds::Scenario& scenario, const controller::Controller& controller, RunMode mode,
                const std::filesystem::path& path, NumericTable* capture = nullptr);
  /// The same columns, every row appended to text instead (a run stepped from outside, written whole later).
  TimeSeriesLog(const worlds::Scenario& scenario, const controller::Controller& controller, RunMode mode,
                std::string& text);

  /// Writes one row: the sample, the metrics' window (or, when no observation fell since the previous
  /// row, the minima at `positions`), the wheels since the previous row; then starts a new window.
  void write_row(const TimeSeriesSample& sample, RunMetrics& metrics, std::span<const double> positions,
                 const WheelTotals* wheels = nullptr);
  void close() { csv_.close(); }

 private:
  const worlds::Scenario& s_;
  const controller::Controller& controller_;
  RunMode mode_;
  bool hybrid_, pairs_, targets_, clearance_;
  CsvWriter csv_;
  WheelTotals last_{};
};

/// The header of timeseries.csv: t_s, V, log10_b, [target rows: target_distance_m, target_robot
/// (the largest robot's first-order distance to its target set at the row's time and that robot,
/// 1-based)], [hybrid: gamma1, gamma2, chi_1.., jump_margin],
/// [2+ robots: min_pair_distance_m, min_pair], [line or circle obstacles: min_obstacle_clearance_m,
/// min_obstacle], [physics: saturation_fraction, slip_mean_mps, slip_max_mps], [baselines:
/// active_constraints, safety_status, solver_iterations], [physics with `estimation`: estimation_columns].
std::vector<std::string> time_series_columns(const worlds::Scenario& scenario, const controller::Controller& controller,
                                             RunMode mode);

}  // namespace hybridnav::engine
