#pragma once
// The kinematic mode: integrates dx/dt = f(x, k) (ideal points) or the unicycles through (26)
// and the uniform scaling, with the jumps of k located on the jump set.

#include "controller/controller.hpp"
#include "engine/controller_events.hpp"
#include "engine/controller_setup.hpp"
#include "engine/run_metrics.hpp"
#include "engine/run_output.hpp"
#include "engine/run.hpp"
#include "engine/time_series_log.hpp"

#include <cstdint>
#include <memory>
#include <set>
#include <span>
#include <vector>

namespace hybridnav::engine {

/// Integrates the scenario in kinematic mode, writing trajectory rows to csv (and the same rows'
/// times to series, when given), events and
/// metrics to the given sinks; a sampled run also fills summary's kinematic_integrator,
/// control_ticks and safety fields. Returns the simulated time reached. Throws RunAborted.
double run_kinematic_loop(const worlds::Scenario& scenario, const ControllerSetup& setup, const RunSettings& settings,
                          CsvWriter& trajectory, std::vector<RunEvent>& events, RunMetrics& metrics,
                          RunSummary& summary, TimeSeriesLog* series = nullptr);

/// The sampled kinematic loop (kinematic.integrator: sampled, every baseline) as a run object,
/// one control tick at a time. Each tick (period T, zero-order hold, no noise, delay or wheel limit):
///   1. sense: the poses of the points P, the metrics (sense_tick);
///   2. control: the scenario's controller at the true poses (decide), or a caller's command;
///   3. log: the controller's events, the trajectory rows at the output period and snapshot ticks;
///   4. move: exact motion over T (points straight at u; unicycles on arcs of constant (v, w),
///      P ahead of the axle) (advance). With kinematic.integrator: robotarium, unicycles move as the
///      Robotarium simulator `rps` steps instead: (v, w) thresholded at its wheel limit (the command
///      logged and applied), forward Euler of the axle midpoint (rps's pose) over T, heading
///      wrapped to (-pi, pi] (controller/robotarium.hpp); P is lookahead_m ahead of that pose.
/// Points have no heading: the controller sees the direction of travel of the last period.
class SampledKinematicRun {
 public:
  /// scenario, setup, trajectory, events and metrics must outlive the run.
  SampledKinematicRun(const worlds::Scenario& scenario, const ControllerSetup& setup, CsvWriter& trajectory,
                      std::vector<RunEvent>& events, RunMetrics& metrics);

  /// Whole control ticks covering the duration; tick() is the next tick to run.
  std::uint64_t tick_count() const { return ticks_; }
  std::uint64_t tick() const { return tick_; }
  bool finished() const { return finished_; }
  bool sensed() const { return sensed_; }
  /// The simulated time of the current tick (s).
  double time_s() const { return t_; }
  bool unicycle() const { return unicycle_; }

  /// One tick: sense_tick(), decide() into the run's own state and command, advance(). Throws
  /// RunAborted (non-finite velocity) or std::logic_error when finished.
  void step();

  /// Senses tick(): the metrics observe the poses; on the final tick its rows are logged and the run
  /// finishes. Does nothing when tick() is already sensed.
  void sense_tick();
  /// The built-in controller at an observation (positions m, headings rad) at time_s(); writes next
  /// and command (next may be the run's own state). Throws RunAborted for a non-finite velocity.
  void decide(std::span<const double> positions, std::span<const double> headings, controller::ControllerState& next,
              controller::ControllerCommand& command) const;
  /// Makes a decision of decide() (made at this tick) the run's: its state becomes the controller
  /// state, advance() records its events. The arguments are swapped in.
  void adopt_decision(controller::ControllerState& next, controller::ControllerCommand& command);
  /// Replaces robot i's command of this tick by (v, w) (m/s, rad/s); a point moves at the velocity
  /// of P that (v, w) gives at its seen heading (the inverse of (26)).
  void set_unicycle_command(std::size_t robot, const controller::UnicycleCommand& command);
  /// Replaces robot i's command of this tick by a velocity of P (m/s, world frame): a point moves at
  /// it, a unicycle at its (v, w) through (26) at the seen heading.
  void set_velocity_command(std::size_t robot, double ux_mps, double uy_mps);
  /// Ends the sensed tick with the current command: controller events (of an adopted decision),
  /// trajectory rows, the exact motion over one period. Throws std::logic_error when no tick is
  /// sensed or the run is finished.
  void advance();

  /// The poses of the sensed tick: P (m) and the heading the controller sees (rad; points: the
  /// direction of travel of the last period).
  std::span<const double> positions() const { return x_; }
  std::span<const double> headings() const { return unicycle_ ? theta_ : heading_out_; }
  /// Whether unicycles step as rps does (kinematic.integrator: robotarium).
  bool robotarium() const { return robotarium_; }
  /// Robot i's axle midpoint (m, world frame): rps's pose; P - lookahead_m (cos, sin)(heading).
  /// Under the robotarium integrator it is the integrated state itself (P is derived from it).
  void axle_position(std::size_t robot, double& x_m, double& y_m) const;
  /// The command of this tick (after advance: the one applied over the last period).
  const controller::ControllerCommand& command() const { return cmd_; }
  const controller::ControllerState& controller_state() const { return state_; }
  /// Fills safety (baselines), kinematic_integrator ("sampled" or "robotarium") and control_ticks.
  void write_summary(RunSummary& summary) const;
  /// Also writes a timeseries.csv row with every trajectory sample (nullptr: none; must outlive the run).
  void set_time_series(TimeSeriesLog* series) { series_ = series; }

 private:
  const worlds::Scenario& s_;
  const controller::Controller& controller_;
  CsvWriter& traj_;
  std::vector<RunEvent>& events_;
  RunMetrics& metrics_;
  TimeSeriesLog* series_{nullptr};
  bool unicycle_{false};
  bool robotarium_{false};
  std::size_t n_{0};
  double period_{0.0};
  std::uint64_t ticks_{0};
  std::uint64_t out_every_{1};
  std::set<std::uint64_t> snapshot_ticks_;

  controller::ControllerState state_;
  std::unique_ptr<controller::ControllerScratch> scratch_;
  controller::ControllerCommand cmd_;
  ControllerEvents tracker_;
  std::vector<double> x_, theta_, heading_out_;
  std::vector<double> axle_;  ///< robotarium: the axle midpoints (rps's poses), integrated
  std::uint64_t tick_{0};
  double t_{0.0};
  bool sensed_{false}, decided_{false}, finished_{false};
  void write_rows();
};

/// True when the run is sampled at the control period (kinematic.integrator: sampled, or any
/// controller but the hybrid one), false when the hybrid flow is integrated in continuous time.
bool kinematic_loop_is_sampled(const worlds::Scenario& scenario, const ControllerSetup& setup);

/// The columns of trajectory.csv in kinematic mode.
std::vector<std::string> kinematic_trajectory_columns();

}  // namespace hybridnav::engine
