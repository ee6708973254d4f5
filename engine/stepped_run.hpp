#pragma once
// The one shape of a run stepped one control tick at a time, in both modes (PhysicsRun in
// engine/physics_run.hpp, SampledKinematicRun in engine/kinematic_loop.hpp). Each tick k at k T
// (engine/tick_clock.hpp), zero-order hold:
//   1. sense (sense_tick): the true poses of the points P (read_true), the metrics on them
//      (measure_true), then the sense step (engine/sense_stage.hpp: noise, delay, estimator)
//      -> the observation the controller reads (observed_positions/headings);
//   2. control (decide): the scenario's controller at the observation, or a caller's command;
//   3. act (advance, the mode's own): physics: wheel noise, motors, the observers, Bullet; kinematic:
//      the logs, the observers, the exact motion over T;
// and the final tick is sensed and seen by the observers, with no command. The observers
// (engine/run_observer.hpp) see every tick and every output sample.

#include "controller/controller.hpp"
#include "engine/controller_events.hpp"
#include "engine/controller_setup.hpp"
#include "engine/run_metrics.hpp"
#include "engine/run_observer.hpp"
#include "engine/run_output.hpp"
#include "engine/run_settings.hpp"
#include "engine/sense_stage.hpp"
#include "engine/tick_clock.hpp"
#include "worlds/scenario.hpp"

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace hybridnav::engine {

/// A run stepped tick by tick: the parts both modes share.
class SteppedRun {
 public:
  virtual ~SteppedRun() = default;
  SteppedRun(const SteppedRun&) = delete;
  SteppedRun& operator=(const SteppedRun&) = delete;

  RunMode mode() const { return mode_; }
  const TickClock& clock() const { return clock_; }
  /// Whole control ticks covering the duration (400 s at 0.033 s: 12122, to 400.026 s).
  std::uint64_t tick_count() const { return clock_.tick_count(); }
  /// The next tick to run; finished() once the final one ran.
  std::uint64_t tick() const { return tick_; }
  bool finished() const { return finished_; }
  bool sensed() const { return sensed_; }
  /// The simulated time of the current (or last) tick (s).
  double time_s() const { return t_; }
  std::size_t robot_count() const { return n_; }

  /// Adds an observer of every tick and output sample (not owned; must outlive the run).
  void add_observer(RunObserver* observer) { observers_.push_back(observer); }
  /// The sense step (to set a pose estimator before the first tick).
  SenseStage& sense_stage() { return sense_; }

  /// One control tick: sense_tick(), decide() into the run's own state and command, then the
  /// mode's advance. Throws RunAborted (controller failure, an observer's limit) or
  /// std::logic_error when already finished.
  void step();
  /// Senses tick(): true poses, metrics, the sense step. On the final tick the observers see it
  /// and the run finishes. Does nothing when tick() is already sensed.
  void sense_tick();
  /// The built-in controller at an observation (positions m, headings rad) at time_s(): writes next
  /// and command (next may be the run's own state). Throws RunAborted for a non-finite velocity.
  /// Changes nothing else.
  void decide(std::span<const double> positions, std::span<const double> headings, controller::ControllerState& next,
              controller::ControllerCommand& command) const;
  /// Makes a decision of decide() (made at this tick) the run's: its state becomes the controller
  /// state; the advance then records its events. The arguments are swapped in.
  void adopt_decision(controller::ControllerState& next, controller::ControllerCommand& command);

  /// The observation of the sensed tick: the sense step's output, what the controller reads.
  std::span<const double> observed_positions() const { return sense_.positions(); }
  std::span<const double> observed_headings() const { return sense_.headings(); }
  /// The true P positions and headings of the sensed tick (m, rad; kinematic points: the
  /// direction of travel of the last period).
  virtual std::span<const double> true_positions() const = 0;
  virtual std::span<const double> true_headings() const = 0;
  /// The command of this tick (after advance: the one applied over the last period).
  const controller::ControllerCommand& command() const { return cmd_; }
  const controller::ControllerState& controller_state() const { return state_; }
  /// Fills the loop's own summary fields (control_ticks, safety; physics or kinematic_integrator).
  virtual void write_summary(RunSummary& summary) const = 0;

 protected:
  SteppedRun(RunMode mode, const worlds::Scenario& scenario, const ControllerSetup& setup,
             const worlds::SensingNoise& noise, std::vector<RunEvent>& events, RunMetrics& metrics);

  /// Reads the true poses of tick() (true_positions/headings after it).
  virtual void read_true() = 0;
  /// The metrics (and the mode's counters) on the true poses at time_s().
  virtual void measure_true() = 0;
  /// The mode's logs written at the final tick (before the observers).
  virtual void log_final_tick() {}
  /// step()'s act part: the command in cmd_ applied over one period (ends with end_tick()).
  virtual void act_on_command() = 0;
  /// The view of the current tick for observers.
  virtual RunTick tick_view(bool last) const = 0;
  /// Shows the current tick to the observers (and the sample, at an output tick).
  void notify_observers(bool last);
  /// Closes the current tick before its motion: the next sense_tick is the next tick's.
  void end_tick() {
    sensed_ = false;
    decided_ = false;
  }

  const worlds::Scenario& s_;
  const controller::Controller& controller_;
  std::vector<RunEvent>& events_;
  RunMetrics& metrics_;
  RunMode mode_;
  TickClock clock_;
  std::size_t n_{0};
  double period_{0.0};
  SenseStage sense_;
  std::vector<RunObserver*> observers_;
  controller::ControllerState state_;
  std::unique_ptr<controller::ControllerScratch> scratch_;
  controller::ControllerCommand cmd_;
  ControllerEvents controller_events_;
  std::uint64_t tick_{0};
  double t_{0.0};
  bool sensed_{false}, decided_{false}, finished_{false};
};

}  // namespace hybridnav::engine
