#pragma once
// The typed run summary: every field of summary.json (docs/outputs.md) as a plain struct, and its
// field tables (engine/json_fields.hpp, in run_summary.cpp): the one conversion to JSON used to
// write it, the strict conversion back used by every reader of run folders (campaigns, merge,
// compare, view, Python), and the key tables of docs/outputs.md. A value that does not exist (no
// obstacle, never converged, a field of another mode) is std::nullopt here and null or absent in JSON.

#include "controller/controller.hpp"
#include "engine/json_fields.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace hybridnav::engine {

enum class RunMode { Kinematic, Physics };
inline constexpr std::string_view kRunModeNames[] = {"kinematic", "physics"};

/// "kinematic" or "physics".
const char* to_string(RunMode mode);

/// How a run ended.
enum class RunStatus { Ok, Failed };
inline constexpr std::string_view kRunStatusNames[] = {"ok", "failed"};

/// "ok" or "failed".
const char* to_string(RunStatus status);

template <>
struct JsonWords<RunMode> {
  static std::span<const std::string_view> names() { return kRunModeNames; }
  static constexpr std::string_view what = "a mode";
};
template <>
struct JsonWords<RunStatus> {
  static std::span<const std::string_view> names() { return kRunStatusNames; }
  static constexpr std::string_view what = "a run status";
};

/// One jump of the hybrid parameter k.
struct JumpRecord {
  double t_s{0.0};               ///< when (s)
  std::vector<double> k_before;  ///< k just before the jump
  std::vector<double> k_after;   ///< k just after
  bool xi_empty{false};          ///< Assumption 2 failed: the fallback corner of A was taken

  friend bool operator==(const JumpRecord&, const JumpRecord&) = default;
};

/// The pair and time of the least pair margin (min_pair_margin).
struct PairMarginAt {
  std::size_t robot_a{1};  ///< robots numbered from 1, robot_a < robot_b
  std::size_t robot_b{2};
  double t_s{0.0};  ///< when (s)

  friend bool operator==(const PairMarginAt&, const PairMarginAt&) = default;
};

/// How an obstacle clearance is measured.
enum class ClearanceKind {
  DistanceM,    ///< "distance_m": signed distance (m) to a line or circle boundary
  FactorValue,  ///< "factor_value": the oriented boundary polynomial's value (other shapes)
};

/// The least clearance of the robots' points P from one obstacle (an obstacle_clearance entry).
struct ObstacleClearance {
  std::string obstacle;  ///< the obstacle's name
  ClearanceKind kind{ClearanceKind::DistanceM};
  std::optional<double> min;  ///< least value over the run (null: never observed)
  std::size_t robot{1};       ///< the robot that reached it (from 1)
  double t_s{0.0};            ///< when (s)

  friend bool operator==(const ObstacleClearance&, const ObstacleClearance&) = default;
};

/// The pair of bodies of the least body distance (min_body_distance).
struct BodyDistanceAt {
  bool robot_robot{true};  ///< "robot_robot", else "robot_obstacle"
  std::size_t robot{1};    ///< the robot (from 1)
  std::string other;       ///< "robot N" or the obstacle's or wall's name

  friend bool operator==(const BodyDistanceAt&, const BodyDistanceAt&) = default;
};

/// Realized wheel slip of one robot over the run (ratios: slip speed over ground speed).
struct WheelSlipStats {
  std::size_t robot{1};  ///< from 1
  double slip_ratio_mean{0.0}, slip_ratio_max{0.0};
  double lateral_slip_ratio_mean{0.0}, lateral_slip_ratio_max{0.0};
  std::uint64_t samples{0};

  friend bool operator==(const WheelSlipStats&, const WheelSlipStats&) = default;
};

/// The wheel radii and axle one robot was built with, and their errors against the nominal values.
struct RobotCalibration {
  std::size_t robot{1};  ///< from 1
  double left_wheel_radius_m{0.0}, right_wheel_radius_m{0.0}, axle_length_m{0.0};
  double left_wheel_radius_error{0.0}, right_wheel_radius_error{0.0}, axle_length_error{0.0};  ///< actual / nominal - 1

  friend bool operator==(const RobotCalibration&, const RobotCalibration&) = default;
};

/// One push on a chassis.
struct PushRecord {
  double t_s{0.0};
  std::size_t robot{1};  ///< from 1
  double impulse_x_Ns{0.0}, impulse_y_Ns{0.0};
  bool random{false};  ///< "random" (noise.push_rate_per_s) or "scripted" (disturbances)

  friend bool operator==(const PushRecord&, const PushRecord&) = default;
};

/// What a physics run realized of the robustness model: contact model, slip, calibration, pushes.
struct RobustnessSummary {
  std::string contact_model;                       ///< "creep" or "coulomb"
  std::optional<double> slip_stiffness_N_per_mps;  ///< creep only
  std::vector<WheelSlipStats> slip;
  std::vector<RobotCalibration> calibration;
  std::vector<PushRecord> pushes;

  friend bool operator==(const RobustnessSummary&, const RobustnessSummary&) = default;
};

/// The fields only physics runs have.
struct PhysicsSummary {
  std::uint64_t contacts_robot_robot{0};            ///< contact onsets between robots
  std::uint64_t contacts_robot_obstacle{0};         ///< contact onsets of robots with walls or obstacles
  double max_penetration_m{0.0};                    ///< deepest penetration (m)
  std::uint64_t too_close_steps{0};                 ///< ticks with two robot centres too close (Robotarium)
  std::uint64_t outside_arena_steps{0};             ///< ticks with a robot centre outside the arena
  std::uint64_t wheel_over_limit_steps{0};          ///< ticks with a clipped wheel command
  double saturation_fraction{0.0};                  ///< clipped wheel commands / all wheel commands
  double slip_mean_mps{0.0};                        ///< mean |rim speed - ground speed| of the wheels (m/s)
  double slip_max_mps{0.0};                         ///< its maximum (m/s)
  std::optional<double> min_body_distance_m;        ///< least distance between bodies (m); null: none seen
  std::optional<BodyDistanceAt> min_body_distance;  ///< which bodies (with min_body_distance_m)
  double physics_dt_s{0.0};                         ///< Bullet step (s)
  std::int64_t physics_substeps{0};                 ///< Bullet steps per control tick
  std::int64_t solver_iterations{0};                ///< Bullet solver iterations
  std::string physics_body;                         ///< "multibody", "rigid" or "planar" (docs/physics.md)
  RobustnessSummary robustness;                     ///< "robustness": slip, calibration, pushes

  friend bool operator==(const PhysicsSummary&, const PhysicsSummary&) = default;
};

/// The safety filter's counters (barrier_certificate and orca controllers only).
struct SafetySummary {
  std::uint64_t safety_infeasible_ticks{0};  ///< ticks whose QP had no solution
  std::uint64_t safety_failed_ticks{0};      ///< ticks whose solver failed
  std::uint64_t safety_fallback_ticks{0};    ///< ticks with an ORCA 3-D fallback LP
  double active_constraints_mean{0.0};       ///< active constraints per tick, averaged

  friend bool operator==(const SafetySummary&, const SafetySummary&) = default;
};

/// summary.json of one run. Fields that every completed run has but a campaign's setup failure
/// (failure_stage "setup") leaves null or out are optional.
struct RunSummary {
  std::string scenario;       ///< the scenario's name
  std::string scenario_file;  ///< the file it was read from
  RunMode mode{RunMode::Physics};
  std::optional<controller::ControllerType> controller;  ///< controller.type (absent only in setup failures)
  std::uint64_t seed{0};
  RunStatus status{RunStatus::Ok};
  std::optional<std::string> error;          ///< why it failed (failed runs only)
  std::optional<std::string> failure_stage;  ///< "setup": a campaign run that could not start
  std::size_t robots{0};
  double sim_time_s{0.0};        ///< simulated time reached (s)
  double wall_time_s{0.0};       ///< wall-clock time of the run (s)
  double real_time_factor{0.0};  ///< sim_time_s / wall_time_s
  std::vector<JumpRecord> jumps;
  std::size_t jump_count{0};
  std::optional<double> min_pair_distance_m;          ///< least distance between two points P (m)
  std::optional<double> min_pair_margin_m;            ///< least distance minus r_i + r_j (m)
  std::optional<PairMarginAt> min_pair_margin;        ///< where (with min_pair_margin_m)
  std::optional<double> min_obstacle_clearance_m;     ///< least distance_m clearance (m); null: no line or circle
  std::vector<ObstacleClearance> obstacle_clearance;  ///< per obstacle
  std::optional<std::uint64_t> collisions;            ///< barrier factor sign changes on the true state
  std::optional<double> final_V;                      ///< V = |p|^2 at the end
  std::optional<double>
      final_target_distance_m;            ///< the largest robot's first-order distance to its targets at the end (m)
  std::vector<double> target_distance_m;  ///< each robot's first-order distance to its targets at the end (m)
  /// completed, and every robot's target distance at most convergence_tolerance_m for the last
  /// convergence_hold_s or longer
  bool converged{false};
  std::optional<double> convergence_tolerance_m;  ///< timing.convergence_tolerance_m (m)
  std::optional<double> convergence_v_tolerance;  ///< older summaries only (the verdict was V < this); never written
  std::optional<double> convergence_hold_s;       ///< the hold time converged needs (s): 5 % of timing.duration_s
  std::optional<double>
      time_to_converge_s;  ///< from when every target distance stays within the tolerance (s; converged runs)
  std::optional<double> mean_speed_mps;             ///< mean speed of the points P over robots and time (m/s)
  std::vector<double> laps;                         ///< signed turns of each P about metrics.laps_center_m
  std::vector<double> laps_per_minute;              ///< laps / simulated minutes
  std::optional<bool> starts_in_jump_set;           ///< the jump condition holds at t = 0
  std::vector<std::string> warnings;                ///< feasibility warnings of hybridnav design
  std::optional<std::uint64_t> control_ticks;       ///< physics and sampled kinematic runs
  std::optional<std::string> kinematic_integrator;  ///< "sampled" for sampled kinematic runs
  std::optional<PhysicsSummary> physics;            ///< physics runs
  std::optional<SafetySummary> safety;              ///< barrier_certificate and orca runs

  bool ok() const { return status == RunStatus::Ok; }
  friend bool operator==(const RunSummary&, const RunSummary&) = default;
};

/// The summary as summary.json holds it, written through its field table (keys sorted; nulls for
/// the null-able fields).
nlohmann::json to_json(const RunSummary& summary);

/// Reads a summary back through the same table. Strict: a value that is not an object, a missing
/// required key, an unknown key, a value of the wrong type, a word that is not one of its key's
/// (status "ok" or "failed", ...), or an incomplete group (physics, safety) throws
/// std::runtime_error "<source>: <key.path>: what is wrong".
RunSummary from_json(const nlohmann::json& json, const std::string& source);

/// summary.json's key tables (docs/outputs.md; `hybridnav validate --summary-keys` prints them):
/// the top level, then each object and group below it.
std::vector<JsonKeyDoc> summary_key_docs();

/// Reads and checks a summary.json file (throws std::runtime_error naming the file and the key).
RunSummary read_run_summary(const std::filesystem::path& path);

/// The summary.json text: to_json dumped with an indent of 2 and a final newline.
std::string summary_text(const RunSummary& summary);

}  // namespace hybridnav::engine
