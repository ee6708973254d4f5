#pragma once
// The physics mode as a run object (the SteppedRun shape of engine/stepped_run.hpp): a const
// configuration (scenario, controller), the run's state (the Bullet world, the sense step, the
// wheel noise streams, contact tracking, counters) and a step() that advances one control tick.
// Each tick (period T, zero-order hold):
//   1. sense: the true pose of each robot's point P from Bullet, then the sense step
//      (engine/sense_stage.hpp): seeded Gaussian noise on position and heading, delayed by
//      noise.delay_ticks ticks, [a pose estimator: with `estimation`, the pose filter and the wheel
//      calibration of engine/state_estimation.hpp see the measurement; the controller reads the
//      filter's estimate];
//   2. control: the scenario's controller (through the Controller interface);
//   3. actuate: wheel speeds from (v, w) (with `estimation.wheel_calibration`: corrected by the
//      calibration's estimate), optional wheel noise a = f (w + b), the motors
//      (which clip each wheel to its limit: the one saturation, counted);
//   4. observe: the observers (trajectory log, progress) see the tick;
//   5. step: physics_substeps Bullet steps of dt = T / substeps, contact onsets, slip.
// Metrics from the true poses go to RunMetrics and the counters, identically for every controller.

#include "common/random_streams.hpp"
#include "controller/controller.hpp"
#include "engine/controller_events.hpp"
#include "engine/controller_setup.hpp"
#include "engine/robustness.hpp"
#include "engine/run_metrics.hpp"
#include "engine/run_output.hpp"
#include "engine/run_settings.hpp"
#include "engine/state_estimation.hpp"
#include "engine/stepped_run.hpp"
#include "engine/time_series_log.hpp"
#include "robots/physics_world.hpp"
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
robots::PhysicsWorldSettings physics_config(const worlds::Scenario& scenario);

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

/// One physics run, tick by tick (the SteppedRun shape; its observation is the noisy, delayed
/// measurement of the sense step).
class PhysicsRun final : public SteppedRun {
 public:
  /// Builds the world (throws std::invalid_argument when it cannot be built). events and metrics
  /// receive what the run measures; both must outlive the run.
  PhysicsRun(const worlds::Scenario& scenario, const ControllerSetup& setup, std::vector<RunEvent>& events,
             RunMetrics& metrics);

  /// Ends the sensed tick with wheel speeds (rad/s, before saturation, one pair per robot):
  /// wheel noise, motors (saturation), the observers, physics_substeps Bullet steps. The logged
  /// (v, w) are the adopted decision's when its wheel speeds are exactly these, else the wheels'
  /// forward kinematics. Throws std::logic_error when no tick is sensed or the run is finished.
  void advance(std::span<const controller::WheelSpeeds> wheels);
  /// The measured poses of the sensed tick (what the controller reads: observed_positions()).
  std::span<const double> measured_positions() const { return observed_positions(); }
  std::span<const double> measured_headings() const { return observed_headings(); }
  /// The true P positions, headings and axle midpoints of the sensed tick (m, rad).
  std::span<const double> true_positions() const override { return p_true_; }
  std::span<const double> true_headings() const override { return theta_true_; }
  std::span<const double> axles() const { return axle_; }
  /// Per robot: whether a wheel of the last applied command was clipped at the speed limit.
  const std::vector<char>& saturated() const { return saturated_; }
  /// The contact pairs touching after the last physics step (kind, robot, other robot or static body).
  const std::set<std::tuple<int, std::size_t, std::size_t>>& active_contacts() const { return active_; }

  const PhysicsCounters& counters() const { return counters_; }
  const robots::PhysicsWorld& world() const { return world_; }
  /// The pose filter and wheel calibration (scenario section `estimation`); nullptr when both are none.
  const StateEstimation* estimation() const { return estimation_ ? &*estimation_ : nullptr; }
  /// Fills the physics-only summary fields (summary.physics: contacts, saturation, slip, ...),
  /// control_ticks and the safety-filter counts (summary.safety).
  void write_summary(RunSummary& summary) const override;

 private:
  using ContactKey = std::tuple<int, std::size_t, std::size_t>;
  void read_true() override;
  void measure_true() override;
  void act_on_command() override;
  RunTick tick_view(bool last) const override;
  void actuate(std::span<const controller::WheelSpeeds> wheels);
  void step_physics();

  const controller::NavigationModel& model_;
  int substeps_{0};
  robots::PhysicsWorld world_;

  std::vector<common::GaussianStream> gain_noise_;
  std::vector<double> wheel_bias_;  // left, right per robot

  std::vector<double> p_true_, theta_true_, axle_;
  std::vector<double> centres_;  ///< the too-close check's offset robot centres (m), x y per robot
  std::vector<controller::WheelSpeeds> wheel_cmd_;
  std::vector<char> saturated_;
  std::optional<StateEstimation> estimation_;  // the sense step's estimator, estimation.* (none: empty)

  PhysicsCounters counters_;
  std::set<ContactKey> active_, now_;
  SlipMonitor slip_monitor_;  // realized slip ratios
  std::vector<robots::ChassisPush> pushes_applied_;
};

/// Writes timeseries.csv rows of physics mode at the ticks of trajectory.csv.
class PhysicsTimeSeriesLog final : public RunObserver {
 public:
  /// estimation: the run's (PhysicsRun::estimation()), whose columns the log writes; may be null.
  PhysicsTimeSeriesLog(RunMetrics& metrics, TimeSeriesLog& log, const StateEstimation* estimation = nullptr)
      : metrics_(metrics), log_(log), estimation_(estimation) {}
  void on_tick(const RunTick& tick) override;
  void on_sample(const RunSample& sample) override;

 private:
  RunMetrics& metrics_;
  TimeSeriesLog& log_;
  const StateEstimation* estimation_{nullptr};
  double slip_max_{0.0};  // since the previous row
  std::vector<double> estimation_row_;
};

/// Writes the trajectory rows of physics mode at the output period and the snapshot ticks.
class PhysicsTrajectoryLog final : public RunObserver {
 public:
  explicit PhysicsTrajectoryLog(CsvWriter& csv) : csv_(csv) {}
  void on_sample(const RunSample& sample) override;

 private:
  CsvWriter& csv_;
};

}  // namespace hybridnav::engine
