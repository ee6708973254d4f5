#pragma once
// The physics mode as a run object: a const configuration (scenario, controller), the run's state
// (the Bullet world, the sensor ring buffer, the noise streams, contact tracking, counters) and a
// step() that advances one control tick. Each tick (period T, zero-order hold):
//   1. sense: the true pose of each robot's point P from Bullet, plus seeded Gaussian noise on
//      position and heading, delayed by noise.delay_ticks ticks;
//   2. control: the scenario's controller (through the Controller interface);
//   3. actuate: wheel speeds from (v, w) (corrected by the calibration's estimate), optional wheel noise a = f (w + b), the motors
//      (which clip each wheel to its limit: the one saturation, counted);
//   4. observe: the observers (trajectory log, progress) see the tick;
//   5. step: physics_substeps Bullet steps of dt = T / substeps, contact onsets, slip.
// Metrics from the true poses go to RunMetrics and the counters, identically for every controller.

#include "controller/controller.hpp"
#include "engine/controller_events.hpp"
#include "engine/controller_setup.hpp"
#include "engine/noise_streams.hpp"
#include "robots/physics_world.hpp"
#include "engine/robustness.hpp"
#include "engine/run.hpp"
#include "engine/run_metrics.hpp"
#include "engine/run_output.hpp"
#include "engine/state_estimation.hpp"
#include "engine/time_series_log.hpp"
#include "worlds/scenario.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <tuple>
#include <vector>

namespace hybridnav::engine {

/// The Bullet world of a scenario: walls, obstacle bodies, ground, robots with their axle at
/// P - L (cos theta, sin theta), dt = control period / substeps.
robots::PhysicsWorldConfig physics_config(const worlds::Scenario& scenario);

/// The columns of trajectory.csv in physics mode: the kinematic ones, then the axle pose, the
/// measured pose, the commanded (v, w) and the commanded and actual wheel speeds.
std::vector<std::string> physics_trajectory_columns();

/// The counters a physics run keeps besides RunMetrics (summary.json fields of docs/outputs.md).
struct PhysicsCounters {
  std::uint64_t too_close_steps{0}, outside_arena_steps{0}, wheel_over_limit_steps{0};
  std::uint64_t clipped_wheels{0}, wheel_commands{0};
  std::uint64_t contacts_robot_robot{0}, contacts_robot_obstacle{0};
  double max_penetration_m{0.0};
  double slip_sum_mps{0.0}, slip_max_mps{0.0};
  std::uint64_t slip_samples{0};
  double slip_tick_max_mps{0.0};  ///< the largest wheel slip of the last physics step (m/s)
  robots::BodyDistance min_body;
};

/// What the observers see of one tick (valid during the call only).
struct PhysicsTick {
  std::uint64_t tick{0};
  double t_s{0.0};
  bool last{false};                       ///< the final tick: sensed and logged, no command
  std::span<const double> positions;      ///< true P (x1, y1, ...) (m, world frame)
  std::span<const double> headings;       ///< true theta (rad)
  std::span<const double> axles;          ///< true axle midpoints (m)
  std::span<const double> measured_positions;  ///< the measurement (m): noisy, delayed, before any filter
  std::span<const double> measured_headings;   ///< (rad)
  const controller::ControllerCommand* command{nullptr};
  const controller::ControllerState* state{nullptr};
  const robots::PhysicsWorld* world{nullptr};
  const PhysicsCounters* counters{nullptr};  ///< the run's counters up to this tick
  const StateEstimation* estimation{nullptr};  ///< the pose filter and wheel calibration (none: null)
};

/// Sees every tick of a physics run (trajectory log, progress, a Python caller...).
class PhysicsTickObserver {
 public:
  virtual ~PhysicsTickObserver() = default;
  virtual void on_tick(const PhysicsTick& tick) = 0;
};

/// One physics run, tick by tick.
class PhysicsRun {
 public:
  /// Builds the world (throws std::invalid_argument when it cannot be built). events and metrics
  /// receive what the run measures; both must outlive the run.
  PhysicsRun(const worlds::Scenario& scenario, const ControllerSetup& setup, std::vector<RunEvent>& events,
             RunMetrics& metrics);

  /// Whole control ticks covering the duration (400 s at 0.033 s: 12122, to 400.026 s).
  std::uint64_t tick_count() const { return ticks_; }
  /// The next tick to run; finished() once the final one ran.
  std::uint64_t tick() const { return tick_; }
  bool finished() const { return finished_; }
  /// The simulated time of the last tick run (s).
  double time_s() const { return t_; }

  void add_observer(PhysicsTickObserver* observer) { observers_.push_back(observer); }

  /// One control tick: sense, control, actuate, observe, step physics. Throws RunAborted
  /// (controller failure, an observer's limit) or std::logic_error when already finished.
  /// Exactly sense_tick(), decide() into the run's own state and command, then advance().
  void step();

  // The same tick in parts, for a caller that chooses the wheel speeds (engine/simulation.hpp).
  /// Senses tick(): true poses, metrics, the measured (noisy, delayed) poses. On the final tick the
  /// observers see it and the run finishes. Does nothing when tick() is already sensed.
  void sense_tick();
  bool sensed() const { return sensed_; }
  /// The built-in controller at an observation (positions m, headings rad) at time_s(): writes next
  /// and command (buffers from the controller; next may be the run's own state). Throws RunAborted
  /// for a non-finite velocity. Changes nothing else.
  void decide(std::span<const double> positions, std::span<const double> headings, controller::ControllerState& next,
              controller::ControllerCommand& command);
  /// Makes a decision of decide() (made at this tick) the run's: its state becomes the controller
  /// state; advance() then records its events and logs its (v, w). The arguments are swapped in.
  void adopt_decision(controller::ControllerState& next, controller::ControllerCommand& command);
  /// Ends the sensed tick with wheel speeds (rad/s, before saturation, one pair per robot):
  /// wheel noise, motors (saturation), the observers, physics_substeps Bullet steps. The logged
  /// (v, w) are the adopted decision's when its wheel speeds are exactly these, else the wheels'
  /// forward kinematics. Throws std::logic_error when no tick is sensed or the run is finished.
  void advance(std::span<const controller::WheelSpeeds> wheels);
  /// The poses the controller reads at the sensed tick: the measurement, or the pose filter's estimate.
  std::span<const double> measured_positions() const { return obs_pos_; }
  std::span<const double> measured_headings() const { return obs_theta_; }
  /// The true P positions, headings and axle midpoints of the sensed tick (m, rad).
  std::span<const double> true_positions() const { return p_true_; }
  std::span<const double> true_headings() const { return theta_true_; }
  std::span<const double> axles() const { return axle_; }
  /// Per robot: whether a wheel of the last applied command was clipped at the speed limit.
  const std::vector<char>& saturated() const { return saturated_; }
  /// The contact pairs touching after the last physics step (kind, robot, other robot or static body).
  const std::set<std::tuple<int, std::size_t, std::size_t>>& active_contacts() const { return active_; }

  const PhysicsCounters& counters() const { return counters_; }
  const robots::PhysicsWorld& world() const { return world_; }
  const controller::ControllerState& controller_state() const { return state_; }
  /// Fills the physics-only summary fields (summary.physics: contacts, saturation, slip, ...),
  /// control_ticks and the safety-filter counts (summary.safety).
  void write_summary(RunSummary& summary) const;

 private:
  using ContactKey = std::tuple<int, std::size_t, std::size_t>;
  void read_true();
  void measure_true();
  void sense();
  void actuate(std::span<const controller::WheelSpeeds> wheels);
  void step_physics();
  std::span<const double> measured_pos() const { return estimation_ ? raw_pos_ : obs_pos_; }
  std::span<const double> measured_theta() const { return estimation_ ? raw_theta_ : obs_theta_; }

  const worlds::Scenario& s_;
  const controller::Controller& controller_;
  const controller::NavigationModel& model_;
  std::vector<RunEvent>& events_;
  RunMetrics& metrics_;
  std::vector<PhysicsTickObserver*> observers_;
  std::size_t n_{0};
  double period_{0.0};
  int substeps_{0};
  std::uint64_t ticks_{0};
  robots::PhysicsWorld world_;

  std::vector<GaussianStream> pose_noise_, heading_noise_, gain_noise_;
  std::vector<double> wheel_bias_;  // left, right per robot

  controller::ControllerState state_;
  std::unique_ptr<controller::ControllerScratch> scratch_;
  controller::ControllerCommand cmd_;
  std::vector<double> p_true_, theta_true_, axle_;
  std::vector<double> centres_;  ///< the too-close check's offset robot centres (m), x y per robot
  std::vector<std::vector<double>> ring_;  // measurements of the last delay + 1 ticks: positions then headings
  std::size_t ring_head_{0};
  std::vector<double> obs_pos_, obs_theta_;     // what the controller reads
  std::vector<double> raw_pos_, raw_theta_;     // the measurement, when an estimation layer reads it
  std::optional<StateEstimation> estimation_;  // estimation.pose_filter / wheel_calibration
  std::vector<controller::WheelSpeeds> wheel_cmd_;
  std::vector<char> saturated_;
  bool decided_{false};  // the controller decided this tick (state_, cmd_ are its)
  bool sensed_{false};

  PhysicsCounters counters_;
  std::set<ContactKey> active_, now_;
  ControllerEvents controller_events_;
  SlipMonitor slip_monitor_;           // realized slip ratios
  std::vector<robots::ChassisPush> pushes_applied_;
  std::uint64_t tick_{0};
  double t_{0.0};
  bool finished_{false};
};

/// Writes timeseries.csv rows of physics mode at the ticks of trajectory.csv.
class PhysicsTimeSeriesLog final : public PhysicsTickObserver {
 public:
  PhysicsTimeSeriesLog(const worlds::Scenario& scenario, std::uint64_t tick_count, RunMetrics& metrics,
                       TimeSeriesLog& log);
  void on_tick(const PhysicsTick& tick) override;

 private:
  RunMetrics& metrics_;
  TimeSeriesLog& log_;
  std::uint64_t out_every_{1};
  std::set<std::uint64_t> snapshot_ticks_;
  double slip_max_{0.0};  // since the previous row
  std::vector<double> estimation_row_;
};

/// Writes the trajectory rows of physics mode at the output period and the snapshot ticks.
class PhysicsTrajectoryLog final : public PhysicsTickObserver {
 public:
  PhysicsTrajectoryLog(const worlds::Scenario& scenario, std::uint64_t tick_count, CsvWriter& csv);
  void on_tick(const PhysicsTick& tick) override;

 private:
  CsvWriter& csv_;
  std::uint64_t out_every_{1};
  std::set<std::uint64_t> snapshot_ticks_;
};

}  // namespace hybridnav::engine
