#pragma once
// A run stepped one control tick at a time by whoever chooses the wheel speeds: the
// scenario's own controller (`hybridnav run`, through step_controller) or a caller's controller
// (the Python module's Simulation). Both go through the same calls, so a caller that steps with
// controller_wheel_speeds() reproduces `hybridnav run` tick for tick:
//   sense (true poses, metrics, noisy delayed measurement) -> [controller decides] ->
//   step(wheel speeds): saturation, wheel noise, motors, observers, Bullet -> sense the next tick.
// KinematicRunStepper does the same for the sampled kinematic loop (SampledKinematicRun): the
// kinematic mode of `hybridnav run` with kinematic.integrator: sampled (and every baseline).

#include "controller/controller.hpp"
#include "controller/unicycle.hpp"
#include "engine/controller_setup.hpp"
#include "engine/kinematic_loop.hpp"
#include "engine/pending_decision.hpp"
#include "engine/physics_run.hpp"
#include "engine/robot_sensors.hpp"
#include "engine/run_metrics.hpp"
#include "engine/run_output.hpp"
#include "worlds/scenario.hpp"

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace hybridnav::engine {

/// One physics run, stepped from outside. scenario, setup, events and metrics must outlive it.
class PhysicsRunStepper {
 public:
  /// Builds the Bullet world (throws std::invalid_argument when it cannot be built).
  PhysicsRunStepper(const worlds::Scenario& scenario, const ControllerSetup& setup, std::vector<RunEvent>& events,
                    RunMetrics& metrics);

  PhysicsRun& run() { return run_; }
  const PhysicsRun& run() const { return run_; }
  std::size_t robot_count() const { return n_; }
  /// Whether the final tick has been sensed (no more commands are taken).
  bool finished() const { return run_.finished(); }

  /// Senses the current tick unless it already is (the observers see the final tick here).
  void sense();

  /// The built-in controller's wheel speeds (rad/s, before saturation) at the measured poses of
  /// the current tick. Its new state is kept pending: the next step() adopts it (jumps, events).
  /// Calling it again in the same tick recomputes from the same state. Throws RunAborted
  /// (non-finite velocity) or std::logic_error when finished.
  std::span<const controller::WheelSpeeds> controller_wheel_speeds();
  /// The same at given poses (P positions x1 y1 ... in m, headings in rad), e.g. filtered ones.
  /// Throws std::invalid_argument for wrong sizes or non-finite values.
  std::span<const controller::WheelSpeeds> controller_wheel_speeds(std::span<const double> positions,
                                                                   std::span<const double> headings);

  /// Applies one wheel-speed pair per robot (rad/s) for the current tick, steps the physics and
  /// senses the next tick. Throws std::invalid_argument (wrong count, non-finite speed; nothing
  /// changes), std::logic_error when finished, RunAborted when an observer stops the run.
  void step(std::span<const controller::WheelSpeeds> wheels);
  /// step(controller_wheel_speeds()): what `hybridnav run` does every tick.
  void step_controller();

  /// Wheel speeds for (v, w) per robot (m/s, rad/s), with each robot's wheel radius and axle.
  std::vector<controller::WheelSpeeds> unicycle_wheel_speeds(
      std::span<const controller::UnicycleCommand> commands) const;
  /// Wheel speeds for velocities of the points P (ux1, uy1, ...; m/s, world frame) through (26) at
  /// the measured headings of the current tick and each robot's lookahead (no scaling, no clipping:
  /// the wheels saturate as usual). Throws std::invalid_argument for a wrong size or non-finite value.
  std::vector<controller::WheelSpeeds> single_integrator_wheel_speeds(std::span<const double> velocities);

 private:
  const worlds::Scenario& s_;
  std::size_t n_{0};
  PhysicsRun run_;
  PendingDecision pending_;  // controller_wheel_speeds' decision in this tick
};

/// One sampled kinematic run, stepped from outside: the same calls as PhysicsRunStepper. Wheel
/// speeds are turned into (v, w) with each robot's wheel radius and axle (no saturation, no noise:
/// the kinematic mode has none). scenario, setup, trajectory, events and metrics must outlive it.
class KinematicRunStepper {
 public:
  KinematicRunStepper(const worlds::Scenario& scenario, const ControllerSetup& setup, CsvWriter& trajectory,
                      std::vector<RunEvent>& events, RunMetrics& metrics);

  SampledKinematicRun& run() { return run_; }
  const SampledKinematicRun& run() const { return run_; }
  std::size_t robot_count() const { return n_; }
  bool finished() const { return run_.finished(); }
  /// Senses the current tick unless it already is.
  void sense();

  /// The built-in controller's wheel speeds (rad/s) at the true poses of the current tick (or at
  /// given ones); pending for the next step as in PhysicsRunStepper. Throws as it does.
  std::span<const controller::WheelSpeeds> controller_wheel_speeds();
  std::span<const controller::WheelSpeeds> controller_wheel_speeds(std::span<const double> positions,
                                                                   std::span<const double> headings);
  /// Applies wheel speeds (rad/s) for the current tick: a robot whose pair is exactly the pending
  /// decision's moves by the controller's own command, any other by the (v, w) of its wheels. Then
  /// senses the next tick. Throws std::invalid_argument (nothing changes) or std::logic_error (finished).
  void step(std::span<const controller::WheelSpeeds> wheels);
  /// Applies (v, w) per robot (m/s, rad/s); see SampledKinematicRun::set_unicycle_command.
  void step_unicycle(std::span<const controller::UnicycleCommand> commands);
  /// Applies velocities of P (ux1, uy1, ...; m/s, world frame); see set_velocity_command.
  void step_single_integrator(std::span<const double> velocities);
  /// step(controller_wheel_speeds()): what `hybridnav run` does every tick.
  void step_controller();

 private:
  bool begin_step();  // checks the run is not finished, adopts a pending decision (whether there was one)

  const worlds::Scenario& s_;
  std::size_t n_{0};
  SampledKinematicRun run_;
  PendingDecision pending_;
};

/// A physics simulation that owns everything a run needs (the scenario, its controller, events,
/// metrics, the trajectory rows of trajectory.csv in memory): what the Python module's Simulation
/// wraps; in kinematic mode a KinematicRunStepper instead, always the sampled loop (the scenario's
/// kinematic.integrator becomes sampled unless it is robotarium). Any exception of the engine while
/// stepping (RunAborted, or another error that is not a refused argument, rethrown as RunAborted)
/// leaves it failed() until reset(); a failed session refuses steps with RunAborted.
class RunSession {
 public:
  /// Builds the Bullet world in physics mode (throws std::invalid_argument when it cannot be built).
  RunSession(worlds::Scenario scenario, ControllerSetup setup, RunMode mode = RunMode::Physics);

  /// Starts again at t = 0 with the same seed (a fresh world, noise streams, metrics and logs).
  void reset();

  const worlds::Scenario& scenario() const { return scenario_; }
  RunMode mode() const { return mode_; }
  /// The physics simulation (physics mode; std::logic_error otherwise).
  PhysicsRunStepper& simulation();
  const PhysicsRunStepper& simulation() const;
  /// The kinematic simulation (kinematic mode; std::logic_error otherwise).
  KinematicRunStepper& kinematic();
  const KinematicRunStepper& kinematic() const;
  /// The run object of either mode (engine/stepped_run.hpp): its observers, sense step, ticks.
  SteppedRun& stepped_run();
  const SteppedRun& stepped_run() const;
  /// Adds an observer of every tick and output sample (a live view), kept across reset() (not
  /// owned; must outlive the session).
  void add_observer(RunObserver* observer);
  /// True when the scenario asked for the continuous-time integrator (the hybrid controller with
  /// kinematic.integrator adaptive or fixed_step) and this kinematic session samples instead.
  bool integrator_replaced() const { return integrator_replaced_; }

  /// Senses the current tick unless it already is; whether the final tick is sensed.
  void sense();
  bool finished() const;
  /// The next tick to command, its time (s) and the final tick's index.
  std::uint64_t tick() const;
  double time_s() const;
  std::uint64_t tick_count() const;
  const RunMetrics& metrics() const { return *metrics_; }
  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }

  /// PhysicsRunStepper::step; a RunAborted marks the session failed and is rethrown.
  void step(std::span<const controller::WheelSpeeds> wheels);
  /// (v, w) per robot (m/s, rad/s): physics through the wheel speeds, kinematic directly.
  void step_unicycle(std::span<const controller::UnicycleCommand> commands);
  /// Velocities of P (m/s, world frame): physics through (26) at the measured headings and the
  /// wheel speeds, kinematic directly (points) or through (26) (unicycles).
  void step_single_integrator(std::span<const double> velocities);
  /// The controller's wheel speeds (at the measured or at the given poses). At the measured poses
  /// a RunAborted fails the session; at other poses (hypothetical) the controller's failure is a
  /// std::invalid_argument and nothing changes. A throw leaves the pending decision as it was.
  std::span<const controller::WheelSpeeds> controller_wheel_speeds();
  std::span<const controller::WheelSpeeds> controller_wheel_speeds(std::span<const double> positions,
                                                                   std::span<const double> headings);

  /// The Robotarium's sensors at the current tick (engine/robot_sensors.hpp): updated by every step.
  const RobotSensors& sensors() const { return *sensors_; }
  /// The range readings of the current tick (7 x N, m; -1: none), drawn at the first call in a tick.
  std::span<const double> distances();

  /// The summary of the run so far, as summary.json would hold it after a run that ended now.
  RunSummary summary() const;
  /// The events so far as events.csv would list them (with "converged" or "failed", sorted).
  std::vector<RunEvent> events() const;
  /// trajectory.csv's rows so far (the same rows, at the output period and the snapshot ticks).
  const NumericTable& trajectory() const { return trajectory_; }
  /// timeseries.csv's text so far (header and rows, as `hybridnav run` writes it).
  const std::string& timeseries_csv() const { return timeseries_; }
  /// V and the least pair distance at every tick so far.
  const RunSeries& series() const { return series_; }

 private:
  template <class F>
  auto guarded(F&& f) -> decltype(f());
  std::vector<double> axle_poses() const;  // kinematic: x, y, theta of each robot's axle midpoint
  void update_sensors();

  worlds::Scenario scenario_;
  ControllerSetup setup_;
  RunMode mode_{RunMode::Physics};
  bool integrator_replaced_{false};
  std::vector<RunEvent> events_;
  RunSeries series_;
  NumericTable trajectory_;
  std::unique_ptr<RunMetrics> metrics_;
  std::unique_ptr<CsvWriter> csv_;
  std::unique_ptr<PhysicsRunStepper> sim_;
  std::unique_ptr<PhysicsTrajectoryLog> log_;
  std::string timeseries_;
  std::unique_ptr<TimeSeriesLog> series_log_;
  std::unique_ptr<PhysicsTimeSeriesLog> physics_series_;
  std::unique_ptr<KinematicRunStepper> kin_;
  std::unique_ptr<RobotSensors> sensors_;
  std::chrono::steady_clock::time_point start_;
  std::string error_;
  std::vector<RunObserver*> observers_;
};

}  // namespace hybridnav::engine
