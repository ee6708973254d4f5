#pragma once
// The kinematic mode: integrates dx/dt = f(x, k) (ideal points) or the unicycles through (26)
// and the uniform scaling, with the jumps of k located on the jump set.

#include "controller/controller.hpp"
#include "engine/controller_events.hpp"
#include "engine/controller_setup.hpp"
#include "engine/run_metrics.hpp"
#include "engine/run_output.hpp"
#include "engine/run_settings.hpp"
#include "engine/stepped_run.hpp"
#include "engine/time_series_log.hpp"

#include <cstdint>
#include <memory>
#include <set>
#include <span>
#include <vector>

namespace hybridnav::engine {

/// Integrates the hybrid flow in continuous time (kinematic.integrator: adaptive or fixed_step,
/// the hybrid controller; see kinematic_loop_is_sampled), writing trajectory rows to csv (and
/// timeseries rows to series, when given), events and metrics to the given sinks; the observers
/// of settings see each output sample (no ticks). Returns the simulated time reached. Throws RunAborted.
double run_continuous_kinematic_loop(const worlds::Scenario& scenario, const ControllerSetup& setup,
                                     const RunSettings& settings, CsvWriter& trajectory, std::vector<RunEvent>& events,
                                     RunMetrics& metrics, TimeSeriesLog* series = nullptr);

/// The sampled kinematic loop (kinematic.integrator: sampled, every baseline) as a run object
/// (the SteppedRun shape of engine/stepped_run.hpp), one control tick at a time. Each tick (period T, zero-order hold,
/// no noise, delay or wheel limit):
///   1. sense: the poses of the points P, the metrics, the (exact) sense step (sense_tick);
///   2. control: the scenario's controller at the observation (decide), or a caller's command;
///   3. log: the controller's events, the trajectory rows at the output period and snapshot ticks,
///      the observers;
///   4. move: exact motion over T (points straight at u; unicycles on arcs of constant (v, w),
///      P ahead of the axle) (advance). With kinematic.integrator: robotarium, unicycles move as the
///      Robotarium simulator `rps` steps instead: (v, w) thresholded at its wheel limit (the command
///      logged and applied), forward Euler of the axle midpoint (rps's pose) over T, heading
///      wrapped to (-pi, pi] (controller/robotarium.hpp); P is lookahead_m ahead of that pose.
/// Points have no heading: the controller sees the direction of travel of the last period.
class SampledKinematicRun final : public SteppedRun {
 public:
  /// scenario, setup, trajectory, events and metrics must outlive the run.
  SampledKinematicRun(const worlds::Scenario& scenario, const ControllerSetup& setup, CsvWriter& trajectory,
                      std::vector<RunEvent>& events, RunMetrics& metrics);

  bool unicycle() const { return unicycle_; }

  /// Replaces robot i's command of this tick by (v, w) (m/s, rad/s); a point moves at the velocity
  /// of P that (v, w) gives at its seen heading (the inverse of (26)).
  void set_unicycle_command(std::size_t robot, const controller::UnicycleCommand& command);
  /// Replaces robot i's command of this tick by a velocity of P (m/s, world frame): a point moves at
  /// it, a unicycle at its (v, w) through (26) at the seen heading.
  void set_velocity_command(std::size_t robot, double ux_mps, double uy_mps);
  /// Ends the sensed tick with the current command: controller events (of an adopted decision),
  /// trajectory rows, the observers, the exact motion over one period. Throws std::logic_error
  /// when no tick is sensed or the run is finished.
  void advance();

  /// The poses of the sensed tick: P (m) and the heading the controller sees (rad; points: the
  /// direction of travel of the last period). The kinematic sense step is exact: the observation
  /// equals them unless an estimator is set.
  std::span<const double> positions() const { return x_; }
  std::span<const double> headings() const { return unicycle_ ? theta_ : heading_out_; }
  std::span<const double> true_positions() const override { return positions(); }
  std::span<const double> true_headings() const override { return headings(); }
  /// Whether unicycles step as rps does (kinematic.integrator: robotarium).
  bool robotarium() const { return robotarium_; }
  /// Robot i's axle midpoint (m, world frame): rps's pose; P - lookahead_m (cos, sin)(heading).
  /// Under the robotarium integrator it is the integrated state itself (P is derived from it).
  void axle_position(std::size_t robot, double& x_m, double& y_m) const;
  /// Fills safety (baselines), kinematic_integrator ("sampled" or "robotarium") and control_ticks.
  void write_summary(RunSummary& summary) const override;
  /// Also writes a timeseries.csv row with every trajectory sample (nullptr: none; must outlive the run).
  void set_time_series(TimeSeriesLog* series) { series_ = series; }

 private:
  void read_true() override {}
  void measure_true() override;
  void log_final_tick() override { write_rows(); }
  void act_on_command() override { advance(); }
  RunTick tick_view(bool last) const override;
  void write_rows();

  CsvWriter& traj_;
  TimeSeriesLog* series_{nullptr};
  bool unicycle_{false};
  bool robotarium_{false};

  std::vector<double> x_, theta_, heading_out_;
  std::vector<double> axle_;  ///< robotarium: the axle midpoints (rps's poses), integrated
};

/// True when the run is sampled at the control period (kinematic.integrator: sampled, or any
/// controller but the hybrid one), false when the hybrid flow is integrated in continuous time.
bool kinematic_loop_is_sampled(const worlds::Scenario& scenario, const ControllerSetup& setup);

/// The columns of trajectory.csv in kinematic mode.
std::vector<std::string> kinematic_trajectory_columns();

}  // namespace hybridnav::engine
