#pragma once
// What a scenario describes, as plain structs with defaults: robots, patrol curves, formation,
// obstacles, controller settings, timing, noise, ground, rendering. Units are in the names.
// Loaded from YAML by worlds/scenario_loader.hpp (schema: docs/scenarios.md).

#include "controller/barrier_certificate.hpp"
#include "controller/baseline_controllers.hpp"
#include "controller/command_scaling.hpp"
#include "controller/controller.hpp"
#include "controller/navigation_problem.hpp"
#include "controller/polynomial.hpp"
#include "worlds/arena.hpp"
#include "worlds/robot_params.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace hybridnav::worlds {

/// A place in a scenario file (1-based line and column; line 0 when unknown).
struct SourceLocation {
  std::string file;
  int line{0};
  int column{0};
};

/// A polynomial together with the text it was written as.
struct PolynomialText {
  std::string text;
  controller::Polynomial polynomial;
};

/// One robot: its initial pose and its controller-facing geometry.
struct ScenarioRobot {
  std::string name;                 ///< label; empty means its number
  Pose2 initial;                    ///< initial pose of the controlled point P (m, m, rad)
  double collision_radius_m{0.15};  ///< r_i: pairs collide when |x_i - x_j| <= r_i + r_j
  double lookahead_m{0.1};          ///< L_i: distance of P ahead of the wheel axle
  RobotBodySettings body;           ///< physical parameters (GRITSbot defaults)
};

/// Patrol polynomials p_{i,j}(x, y), written in one robot's local x, y, for some robots.
struct ScenarioPatrol {
  std::vector<std::size_t> robots;          ///< 0-based robot indices the curve applies to
  std::vector<PolynomialText> polynomials;  ///< in variables x, y
};

/// Which side of an obstacle's boundary polynomial is free space.
enum class FreeSide { Initial, Positive, Negative };

/// An obstacle: a boundary polynomial s(x, y) for the controller, and an optional body.
struct ScenarioObstacle {
  std::string name;
  PolynomialText boundary;                ///< in variables x, y
  FreeSide free_side{FreeSide::Initial};  ///< Initial: the side each robot starts on
  ObstacleGeometry geometry;              ///< physical body (Kind::None: controller only)
};

/// The constant positive definite W of the closed-form design Lambda = J W J^T, f_b = -W J^T p.
struct WeightMatrixSettings {
  enum class Kind { Identity, Scalar, Diagonal, AgentBlocks, Full };
  Kind kind{Kind::Identity};
  std::vector<controller::Rational> values;  ///< Scalar: 1; Diagonal: 2N; AgentBlocks: N*N; Full: 4N^2
};

/// Explicit Algorithm 1 output, to reproduce a paper's printed f_b, g and Lambda.
struct ExplicitDesignSettings {
  std::vector<PolynomialText> f_b;                  ///< 2N entries, in x1, y1, ..., xN, yN
  std::vector<std::vector<PolynomialText>> g;       ///< 2N rows of h columns
  std::vector<std::vector<PolynomialText>> lambda;  ///< s rows of s columns
};

/// Which controller drives the robots (controller.type).
using ControllerType = controller::ControllerType;

/// How the barrier combines its factors (controller.barrier).
using BarrierKind = controller::BarrierKind;

/// Which b each robot's block of the local barrier's field uses (controller.local_barrier.scope).
enum class LocalBarrierScope {
  Auto,   ///< tuning: auto chooses by its check runs; tuning: manual takes Team
  Team,   ///< b of the whole team (the paper's field with the local b)
  Group,  ///< b_G per robot group, and each group's patrol yields to the robots it closes in on
};

/// b per group's yield release (controller.local_barrier.yield_release).
enum class YieldRelease {
  Auto,  ///< on with tuning: auto, off with tuning: manual
  On,    ///< a robot's yield credits its neighbour's opening of the gap (LocalBarrierSettings::yield_release)
  Off,   ///< each robot yields on its own patrol alone
};

/// The local barrier's deltas (controller.local_barrier); unset values come from the margin.
struct LocalBarrierScenarioSettings {
  /// Distance beyond contact at which a factor stops counting (m); unset: 2 v_max (15 T), the
  /// distance two robots at the largest speed limit v_max close in 15 control periods T (0.198 m).
  std::optional<double> margin_m;
  std::optional<double> pair_delta_m2;           ///< delta of every pair factor (m^2); unset: from the margin
  std::map<std::string, double> obstacle_delta;  ///< per obstacle name, in its polynomial's units
  LocalBarrierScope scope{LocalBarrierScope::Auto};
  /// kappa of the swirl: the collision term -gamma2 a eta becomes -gamma2 a (eta + kappa R eta), R
  /// the quarter turn counterclockwise per robot; unset: 0, or 1 under tuning: auto.
  std::optional<double> swirl_kappa;
  /// kappa of the slide along the columns of g whose chi is 0 (chi units: gamma1 b^2 kappa m/s);
  /// unset: 0, or from the scales under tuning: auto.
  std::optional<double> slide_kappa;
  YieldRelease yield_release{YieldRelease::Auto};  ///< b per group: credit the neighbour's opening
};

/// Where the hybrid controller's A, k(0), b_min and mu come from (controller.tuning).
enum class Tuning {
  Manual,  ///< as written (and the defaults)
  Auto,    ///< derived from the scenario's own scales, then checked by a short kinematic run
};

/// Settings of the controllers.
struct ControllerSettings {
  ControllerType type{ControllerType::Hybrid};
  controller::BaselineSettings
      baseline;  ///< the baselines' nominal and unicycle map (task_gain, unicycle_map, si_to_uni)
  controller::BarrierCertificateSettings barrier_certificate;  ///< the solver's own tolerances keep their defaults
  controller::OrcaSettings orca;
  /// The hybrid controller's settings as the controller takes them: mu, gamma1, gamma2, chi (one
  /// entry per column of g, or one for all; empty: the default), the chi scaling and its d0,
  /// b_min, the dwell time, the jump tolerance and the barrier kind. Its local_barrier is derived
  /// by engine/ from local_barrier below (margins from the speed limits, deltas by obstacle name).
  controller::HybridSettings hybrid;
  WeightMatrixSettings weight_matrix;  ///< W
  std::optional<ExplicitDesignSettings> explicit_design;
  /// How the unicycle commands are scaled to the actuator limits (Section 5): velocity_scaling
  /// slow_only (speed_up false: F = min{1, s vmax / max|v_i|, s wmax / max|w_i|}) or to_limit,
  /// and speed_fraction s (the paper's 1/2).
  controller::CommandScaling scaling;
  LocalBarrierScenarioSettings local_barrier;
  Tuning tuning{Tuning::Manual};
  /// tuning is Auto because the scenario wrote none of kTuningKeys (not a key; validate --describe says so)
  bool tuning_defaulted{false};
};

/// The controller keys that make a scenario's tuning its own: with none of them written, a hybrid
/// scenario gets controller.tuning: auto (and kinematic.limit_speed: true unless written).
inline constexpr const char* kTuningKeys[] = {"tuning",   "gamma1", "gamma2", "chi",
                                              "chi_mode", "b_min",  "mu",     "explicit"};

/// Physics settings: `reference` (multibody robots, 16 substeps, 10 solver iterations) or `fast`
/// (rigid-body robots under the creep contact, kFastSubsteps, kFastSolverIterations; accuracy
/// against the reference: docs/physics.md).
enum class PhysicsProfile { Reference, Fast };
inline constexpr int kReferenceSubsteps = 16;
inline constexpr int kReferenceSolverIterations = 10;
inline constexpr int kFastSubsteps = 8;
inline constexpr int kFastSolverIterations = 5;

/// Fixed rates and duration.
struct TimingSettings {
  double duration_s{30.0};         ///< simulated time
  double control_period_s{0.033};  ///< controller tick (zero-order hold between ticks)
  /// Sets the defaults of physics_substeps and solver_iterations (explicit keys win).
  PhysicsProfile physics_profile{PhysicsProfile::Fast};
  int physics_substeps{kFastSubsteps};           ///< physics steps per control tick (dt = period / substeps)
  int solver_iterations{kFastSolverIterations};  ///< Bullet constraint-solver iterations per step
  double output_period_s{0.033};                 ///< trajectory.csv sample period
  /// A run has converged when every robot's first-order distance to its target set stays at most
  /// this (m) for the hold time (docs/outputs.md): 5 mm, a twentieth of a GRITSbot's width and
  /// several times the pose noise of the Robotarium's tracking (about 1 mm).
  double convergence_tolerance_m{0.005};
};

/// Kinematic-mode integration.
struct KinematicSettings {
  enum class Model { Point, Unicycle };
  /// Adaptive, FixedStep: the hybrid controller's flow integrated in continuous time with located
  /// jumps (the paper's Section 4). Sampled: any controller at the control period with a
  /// zero-order hold, integrated exactly (the baselines always run sampled). Robotarium: as
  /// Sampled, but each tick steps as the Robotarium simulator (`rps`) does: wheels thresholded,
  /// forward Euler of the axle midpoint, heading wrapped (controller/robotarium.hpp); unicycles at
  /// a control period of 0.033 s only.
  enum class Integrator { Adaptive, FixedStep, Sampled, Robotarium };
  Model model{Model::Point};
  Integrator integrator{Integrator::Adaptive};
  double rel_tol{1e-8};       ///< adaptive: relative error tolerance per step
  double abs_tol{1e-10};      ///< adaptive: absolute error tolerance per step (m)
  double max_step_s{0.01};    ///< adaptive: largest step
  double fixed_step_s{1e-4};  ///< fixed-step: RK4 step
  /// Point model, adaptive or fixed-step: scale every P's velocity by one factor so that none
  /// exceeds speed_fraction x its v_max_mps (off: f unscaled, as in the paper's Section 4).
  bool limit_speed{false};
};

/// Sensing noise: what the sense step does to the measured poses (engine/sense_stage.hpp; physics
/// mode only, the kinematic mode senses exactly).
struct SensingNoise {
  double pose_sigma_m{0.0};       ///< Gaussian noise on each measured coordinate of P (m)
  double heading_sigma_rad{0.0};  ///< Gaussian noise on the measured heading (rad)
  int delay_ticks{0};             ///< measurement delay, in control ticks
};

/// Actuation noise on the commanded wheel speeds (engine/physics_run.cpp): a = f (w + b).
struct ActuationNoise {
  double wheel_gain_sigma{0.0};        ///< f ~ N(1, sigma), drawn every tick per wheel
  double wheel_bias_sigma_radps{0.0};  ///< b ~ N(0, sigma) (rad/s), drawn once per wheel per run
};

/// Calibration errors the controller does not know, drawn once per run from the seed
/// (engine/robustness.hpp): each wheel's actual radius is nominal * (1 + e), e ~ N(0, sigma)
/// (fraction, at most 0.1), and the actual axle length likewise.
struct CalibrationError {
  double wheel_radius_sigma{0.0};  ///< fraction of the nominal radius
  double axle_length_sigma{0.0};   ///< fraction of the nominal axle length
};

/// Random pushes on the chassis (engine/robustness.hpp): a Poisson process per robot.
struct RandomPushes {
  double rate_per_s{0.0};  ///< Poisson rate per robot (1/s)
  double impulse_Ns{0.0};  ///< impulse magnitude (N s), direction uniform
};

/// The scenario's noise section, split by what each part disturbs; its keys stay flat
/// (noise.pose_sigma_m, noise.wheel_gain_sigma, ...: docs/scenarios.md).
struct NoiseSettings {
  SensingNoise sensing;
  ActuationNoise actuation;
  CalibrationError calibration;
  RandomPushes pushes;
};

/// Estimation between the sensor and the controller (physics mode, docs/estimation.md): a pose
/// filter and online wheel calibration per robot, for every controller. Unset noise figures come
/// from the noise section.
struct EstimationSettings {
  enum class PoseFilter { None, Kalman };
  enum class WheelCalibration { None, Online };
  PoseFilter pose_filter{PoseFilter::None};
  WheelCalibration wheel_calibration{WheelCalibration::None};
  std::optional<double> measurement_sigma_m;  ///< filter's measurement noise on P (m); unset: noise.pose_sigma_m
  std::optional<double> measurement_heading_sigma_rad;  ///< on theta (rad); unset: noise.heading_sigma_rad
  /// Filter's process noise on each rim speed, a fraction of it; unset: the root sum of squares of
  /// noise.wheel_gain_sigma, wheel_radius_sigma and axle_length_sigma, at least 0.02.
  std::optional<double> process_wheel_fraction;
  double process_position_walk_m_per_sqrts{0.0005};  ///< random walk of P in the filter (m / sqrt(s))
  double process_heading_walk_rad_per_sqrts{0.005};  ///< and of theta (rad / sqrt(s))
  double calibration_forgetting{0.999};              ///< RLS forgetting factor per control tick, (0, 1]
  double calibration_window_s{2.0};                  ///< the pose-increment window of the calibration (s)
  /// The body's response lags the calibration starts from (s): a GRITSbot's step responses on the
  /// default creep floor (docs/estimation.md); the calibration then estimates them online.
  double calibration_initial_speed_lag_s{0.028};
  double calibration_initial_turn_lag_s{0.017};
};

/// A scripted push: an impulse on a robot's chassis at a given time (world frame).
struct ScriptedPush {
  double t_s{0.0};
  std::size_t robot{0};  ///< 0-based (1-based in the YAML file)
  double impulse_x_Ns{0.0};
  double impulse_y_Ns{0.0};
};

/// Snapshot pictures written during a run.
struct SnapshotSettings {
  std::vector<double> times_s;  ///< simulated times of the snapshots
  int width_px{1280};
  int height_px{800};
  double trail_s{0.0};  ///< trail length behind each robot (0: the whole path)
  bool plots{false};    ///< also write the run's plots (hybridnav render --plots) into plots/
};

/// How a run is judged.
struct MetricsSettings {
  /// V = |p|^2 (the polynomials' units): the reference line of the V plot only; the verdict is
  /// timing.convergence_tolerance_m (m)
  double convergence_v_tolerance{1e-4};
  double too_close_m{0.135};         ///< Robotarium check: robot centres closer than this...
  double too_close_offset_m{0.025};  ///< ...each centre taken this far ahead of the axle
  double laps_center_x_m{0.0};       ///< laps are counted as turns of P about this point
  double laps_center_y_m{0.0};
};

/// A whole scenario.
struct Scenario {
  int version{1};
  std::string name;
  std::string description;
  std::uint64_t seed{1};
  Arena arena;
  std::vector<ScenarioRobot> robots;
  std::vector<ScenarioPatrol> patrol;
  std::vector<PolynomialText> formation;  ///< in x1, y1, ..., xN, yN
  std::vector<ScenarioObstacle> obstacles;
  std::vector<WallSegment> segments;  ///< the Robotarium's line-segment obstacles (physics, sensors, pictures)
  ControllerSettings controller;
  TimingSettings timing;
  KinematicSettings kinematic;
  NoiseSettings noise;
  EstimationSettings estimation;           ///< pose filter and wheel calibration (physics mode)
  std::vector<ScriptedPush> disturbances;  ///< scripted pushes (physics mode)
  Ground ground;
  SnapshotSettings snapshots;
  MetricsSettings metrics;

  std::vector<std::string> load_warnings;           ///< "file:line:col: warning: ..." lines
  std::string source_file;                          ///< the file it was read from
  std::map<std::string, SourceLocation> locations;  ///< where each key path was written
};

/// The location recorded for a key path, or one naming just the file.
SourceLocation location_of(const Scenario& s, const std::string& key_path);

}  // namespace hybridnav::worlds
