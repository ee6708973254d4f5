#include "engine/run_summary.hpp"

#include "common/text_file.hpp"

#include <stdexcept>

namespace hybridnav::engine {

using nlohmann::json;

const char* to_string(RunMode mode) { return kRunModeNames[static_cast<std::size_t>(mode)].data(); }

const char* to_string(RunStatus status) { return kRunStatusNames[static_cast<std::size_t>(status)].data(); }

namespace {
// The words of summary.json's enums and word-valued texts, in enum order.
constexpr std::string_view kClearanceKindNames[] = {"distance_m", "factor_value"};
constexpr std::string_view kContactModels[] = {"creep", "coulomb"};
constexpr std::string_view kPhysicsBodies[] = {"multibody", "rigid", "planar"};
constexpr std::string_view kBodyPairKinds[] = {"robot_robot", "robot_obstacle"};
constexpr std::string_view kPushKinds[] = {"random", "scripted"};
}  // namespace

template <>
struct JsonWords<ClearanceKind> {
  static std::span<const std::string_view> names() { return kClearanceKindNames; }
  static constexpr std::string_view what = "a clearance kind";
};
template <>
struct JsonWords<controller::ControllerType> {
  static std::span<const std::string_view> names() { return controller::kControllerTypeNames; }
  static constexpr std::string_view what = "a controller";
};

// Every struct of summary.json with a table of its own (declared before the tables that hold them).
template <>
struct JsonTable<JumpRecord> {
  static const JsonFieldTable<JumpRecord>& get();
};
template <>
struct JsonTable<PairMarginAt> {
  static const JsonFieldTable<PairMarginAt>& get();
};
template <>
struct JsonTable<ObstacleClearance> {
  static const JsonFieldTable<ObstacleClearance>& get();
};
template <>
struct JsonTable<BodyDistanceAt> {
  static const JsonFieldTable<BodyDistanceAt>& get();
};
template <>
struct JsonTable<WheelSlipStats> {
  static const JsonFieldTable<WheelSlipStats>& get();
};
template <>
struct JsonTable<RobotCalibration> {
  static const JsonFieldTable<RobotCalibration>& get();
};
template <>
struct JsonTable<PushRecord> {
  static const JsonFieldTable<PushRecord>& get();
};
template <>
struct JsonTable<RobustnessSummary> {
  static const JsonFieldTable<RobustnessSummary>& get();
};
template <>
struct JsonTable<PhysicsSummary> {
  static const JsonFieldTable<PhysicsSummary>& get();
};
template <>
struct JsonTable<SafetySummary> {
  static const JsonFieldTable<SafetySummary>& get();
};
template <>
struct JsonTable<RunSummary> {
  static const JsonFieldTable<RunSummary>& get();
};

namespace {

constexpr auto kRequired = JsonPresence::Required;
constexpr auto kAlways = JsonPresence::Always;
constexpr auto kWhenSet = JsonPresence::WhenSet;

// A bool written as one of two words (words[0]: true).
template <class T>
JsonField<T> two_word_field(std::string_view key, bool T::*member, std::span<const std::string_view> words,
                            std::string_view what, std::string_view doc) {
  return json_custom_field<T>(
      key, json_detail::backticked_words(words), {}, kRequired, doc,
      [member, words](const T& t) -> std::optional<json> { return std::string(words[t.*member ? 0 : 1]); },
      [member, words, what](const json* v, const JsonPlace& at, T& t) {
        t.*member = json_detail::read_word(*v, at, words, what) == 0;
      });
}

// Two numbers of a struct written as one list [a, b].
template <class T, class V>
JsonField<T> pair_field(std::string_view key, V T::*a, V T::*b, std::string type, std::string_view unit,
                        std::string_view doc, std::string what_two) {
  return json_custom_field<T>(
      key, std::move(type), unit, kRequired, doc,
      [a, b](const T& t) -> std::optional<json> {
        return json::array({t.*a, t.*b});
      },
      [a, b, what_two](const json* v, const JsonPlace& at, T& t) {
        json_detail::require_list(*v, at);
        if (v->size() != 2) at.fail(what_two);
        t.*a = static_cast<V>(JsonValue<std::conditional_t<std::is_floating_point_v<V>, double, std::uint64_t>>::read(
            (*v)[0], at.item(0)));
        t.*b = static_cast<V>(JsonValue<std::conditional_t<std::is_floating_point_v<V>, double, std::uint64_t>>::read(
            (*v)[1], at.item(1)));
      });
}

}  // namespace

const JsonFieldTable<JumpRecord>& JsonTable<JumpRecord>::get() {
  using T = JumpRecord;
  static const JsonFieldTable<T> table{{
      json_field("t_s", &T::t_s, "s", kRequired, "when"),
      json_field("k_before", &T::k_before, "", kRequired, "k just before the jump"),
      json_field("k_after", &T::k_after, "", kRequired, "k just after"),
      json_field("xi_empty", &T::xi_empty, "", kRequired, "Assumption 2 failed: the fallback corner of A was taken"),
  }};
  return table;
}

const JsonFieldTable<PairMarginAt>& JsonTable<PairMarginAt>::get() {
  using T = PairMarginAt;
  static const JsonFieldTable<T> table{{
      pair_field("robots", &T::robot_a, &T::robot_b, "[integer, integer]", "", "the pair, robots numbered from 1",
                 "must list two robots"),
      json_field("t_s", &T::t_s, "s", kRequired, "when"),
  }};
  return table;
}

const JsonFieldTable<ObstacleClearance>& JsonTable<ObstacleClearance>::get() {
  using T = ObstacleClearance;
  static const JsonFieldTable<T> table{{
      json_field("obstacle", &T::obstacle, "", kRequired, "the obstacle's name"),
      json_field("kind", &T::kind, "", kRequired,
                 "`distance_m`: signed distance (m) to a line or circle boundary; `factor_value`: the oriented "
                 "boundary polynomial's value (other shapes)"),
      json_field("min", &T::min, "", kAlways, "least value over the run, in the unit of `kind` (null: never observed)"),
      json_field("robot", &T::robot, "", kRequired, "the robot that reached it (from 1)"),
      json_field("t_s", &T::t_s, "s", kRequired, "when"),
  }};
  return table;
}

const JsonFieldTable<BodyDistanceAt>& JsonTable<BodyDistanceAt>::get() {
  using T = BodyDistanceAt;
  static const JsonFieldTable<T> table{{
      two_word_field("kind", &T::robot_robot, kBodyPairKinds, "a body pair kind",
                     "chassis to chassis, or chassis to wall or obstacle"),
      json_field("robot", &T::robot, "", kRequired, "the robot (from 1)"),
      json_field("other", &T::other, "", kRequired, "`robot N` or the obstacle's or wall's name"),
  }};
  return table;
}

const JsonFieldTable<WheelSlipStats>& JsonTable<WheelSlipStats>::get() {
  using T = WheelSlipStats;
  static const JsonFieldTable<T> table{{
      json_field("robot", &T::robot, "", kRequired, "the robot (from 1)"),
      json_field("slip_ratio_mean", &T::slip_ratio_mean, "", kRequired,
                 "mean of |rim - ground| / max(|rim|, |ground|) per wheel and tick, while that speed is at least "
                 "0.01 m/s"),
      json_field("slip_ratio_max", &T::slip_ratio_max, "", kRequired, "its maximum"),
      json_field("lateral_slip_ratio_mean", &T::lateral_slip_ratio_mean, "", kRequired,
                 "mean sideways speed of the wheel centre over the same speed"),
      json_field("lateral_slip_ratio_max", &T::lateral_slip_ratio_max, "", kRequired, "its maximum"),
      json_field("samples", &T::samples, "", kRequired, "wheel ticks counted"),
  }};
  return table;
}

const JsonFieldTable<RobotCalibration>& JsonTable<RobotCalibration>::get() {
  using T = RobotCalibration;
  static const JsonFieldTable<T> table{{
      json_field("robot", &T::robot, "", kRequired, "the robot (from 1)"),
      json_field("left_wheel_radius_m", &T::left_wheel_radius_m, "m", kRequired,
                 "the left wheel radius the Bullet body was built with"),
      json_field("right_wheel_radius_m", &T::right_wheel_radius_m, "m", kRequired, "the right wheel radius"),
      json_field("axle_length_m", &T::axle_length_m, "m", kRequired, "the axle length"),
      json_field("left_wheel_radius_error", &T::left_wheel_radius_error, "", kRequired, "actual / nominal - 1"),
      json_field("right_wheel_radius_error", &T::right_wheel_radius_error, "", kRequired, "actual / nominal - 1"),
      json_field("axle_length_error", &T::axle_length_error, "", kRequired, "actual / nominal - 1"),
  }};
  return table;
}

const JsonFieldTable<PushRecord>& JsonTable<PushRecord>::get() {
  using T = PushRecord;
  static const JsonFieldTable<T> table{{
      json_field("t_s", &T::t_s, "s", kRequired, "start of the step that applied it"),
      json_field("robot", &T::robot, "", kRequired, "the robot pushed (from 1)"),
      pair_field("impulse_Ns", &T::impulse_x_Ns, &T::impulse_y_Ns, "[number, number]", "N s", "the impulse [x, y]",
                 "must be [x, y]"),
      two_word_field("kind", &T::random, kPushKinds, "a push kind",
                     "`random` (`noise.push_rate_per_s`) or `scripted` (`disturbances`)"),
  }};
  return table;
}

const JsonFieldTable<RobustnessSummary>& JsonTable<RobustnessSummary>::get() {
  using T = RobustnessSummary;
  static const JsonFieldTable<T> table{{
      json_word_field("contact_model", &T::contact_model, kContactModels, "a contact model",
                      "the wheel-ground model of the run"),
      json_field("slip_stiffness_N_per_mps", &T::slip_stiffness_N_per_mps, "N/(m/s)", kWhenSet, "creep only"),
      json_field("slip", &T::slip, "", kRequired, "realized wheel slip, per robot"),
      json_field("calibration", &T::calibration, "", kRequired,
                 "the wheel radii and axle each robot was built with, and their errors"),
      json_field("pushes", &T::pushes, "", kRequired, "every push applied"),
      json_custom_field<T>(
          "push_count", JsonValue<std::uint64_t>::type(), "", kRequired, "their number",
          [](const T& t) -> std::optional<json> { return t.pushes.size(); },
          [](const json* v, const JsonPlace& at, T& t) {  // after pushes (table order)
            if (JsonValue<std::uint64_t>::read(*v, at) != t.pushes.size()) at.fail("does not match the pushes listed");
          }),
  }};
  return table;
}

const JsonFieldTable<PhysicsSummary>& JsonTable<PhysicsSummary>::get() {
  using T = PhysicsSummary;
  static const JsonFieldTable<T> table{{
      json_field(
          "contacts_robot_robot", &T::contacts_robot_robot, "", kRequired,
          "contact onsets between robots (Bullet manifolds with penetrating or loaded points); each is an event"),
      json_field("contacts_robot_obstacle", &T::contacts_robot_obstacle, "", kRequired,
                 "contact onsets of robots with walls or obstacle bodies"),
      json_field("max_penetration_m", &T::max_penetration_m, "m", kRequired, "deepest penetration seen"),
      json_field("too_close_steps", &T::too_close_steps, "", kRequired,
                 "ticks in which two robot centres, each taken 0.025 m ahead, are closer than 0.135 m (Robotarium)"),
      json_field("outside_arena_steps", &T::outside_arena_steps, "", kRequired,
                 "ticks in which a robot's centre is outside the arena"),
      json_field("wheel_over_limit_steps", &T::wheel_over_limit_steps, "", kRequired,
                 "ticks in which a wheel command (after the wheel noise) exceeded its limit and was clipped"),
      json_field("saturation_fraction", &T::saturation_fraction, "", kRequired,
                 "clipped wheel commands / all wheel commands (each wheel is clipped once, at the motor)"),
      json_field("slip_mean_mps", &T::slip_mean_mps, "m/s", kRequired,
                 "mean |rim speed - ground speed| of the wheels, sampled every tick"),
      json_field("slip_max_mps", &T::slip_max_mps, "m/s", kRequired, "its maximum"),
      json_field("min_body_distance_m", &T::min_body_distance_m, "m", kAlways,
                 "least distance between physical bodies (chassis to chassis, chassis to wall or obstacle); null: none "
                 "seen"),
      json_field("min_body_distance", &T::min_body_distance, "", kWhenSet, "which bodies (with `min_body_distance_m`)"),
      json_field("physics_dt_s", &T::physics_dt_s, "s", kRequired, "the Bullet step"),
      json_field("physics_substeps", &T::physics_substeps, "", kRequired, "Bullet steps per control tick"),
      json_field("solver_iterations", &T::solver_iterations, "", kRequired, "Bullet solver iterations"),
      json_word_field("physics_body", &T::physics_body, kPhysicsBodies, "a physics body",
                      "the robots' Bullet body: `multibody` (reference profile, Coulomb contact), `rigid` (fast "
                      "profile under creep) or `planar` (docs/physics.md)"),
      json_field("robustness", &T::robustness, "", kRequired,
                 "what the run realized of the robustness model: contact model, slip, calibration, pushes"),
  }};
  return table;
}

const JsonFieldTable<SafetySummary>& JsonTable<SafetySummary>::get() {
  using T = SafetySummary;
  static const JsonFieldTable<T> table{{
      json_field("safety_infeasible_ticks", &T::safety_infeasible_ticks, "", kRequired,
                 "ticks whose barrier-certificate QP had no solution (its last iterate, scaled into the speed limit, "
                 "was used)"),
      json_field("safety_failed_ticks", &T::safety_failed_ticks, "", kRequired,
                 "ticks whose solver failed (iteration limit or inaccurate)"),
      json_field("safety_fallback_ticks", &T::safety_fallback_ticks, "", kRequired,
                 "ORCA ticks in which some robot's LP was infeasible and the 3-D fallback LP decided it"),
      json_field("active_constraints_mean", &T::active_constraints_mean, "", kRequired,
                 "active constraints per tick, averaged over the ticks"),
  }};
  return table;
}

const JsonFieldTable<RunSummary>& JsonTable<RunSummary>::get() {
  using T = RunSummary;
  static const JsonFieldTable<T> table{
      {
          // status first: a file without it is not a run summary (a campaign's run.json).
          json_field("status", &T::status, "", kRequired, "`ok` or `failed` (then `error` says why)"),
          json_field("scenario", &T::scenario, "", kRequired, "the scenario's name"),
          json_field("scenario_file", &T::scenario_file, "", kRequired, "the file it was read from"),
          json_field("mode", &T::mode, "", kRequired, "the run's mode"),
          json_field("controller", &T::controller, "", kWhenSet,
                     "`controller.type` (left out only by a campaign run whose scenario did not load)"),
          json_field("seed", &T::seed, "", kRequired, "the run's seed"),
          json_field("error", &T::error, "", kWhenSet, "why the run failed (failed runs only)"),
          json_field("failure_stage", &T::failure_stage, "", kWhenSet,
                     "`setup`: a campaign run that could not start (its metrics null or empty)"),
          json_field("robots", &T::robots, "", kRequired, "the number of robots"),
          json_field("sim_time_s", &T::sim_time_s, "s", kRequired, "simulated time reached"),
          json_field("wall_time_s", &T::wall_time_s, "s", kRequired, "wall-clock time of the run"),
          json_field("real_time_factor", &T::real_time_factor, "", kRequired, "`sim_time_s` / `wall_time_s`"),
          json_field("jumps", &T::jumps, "", kRequired, "every jump of k"),
          json_field("jump_count", &T::jump_count, "", kRequired, "their number"),
          json_field("min_pair_distance_m", &T::min_pair_distance_m, "m", kAlways,
                     "least distance between two robots' points P over the run"),
          json_field("min_pair_margin_m", &T::min_pair_margin_m, "m", kAlways, "least distance minus (r_i + r_j)"),
          json_field("min_pair_margin", &T::min_pair_margin, "", kWhenSet, "the pair and time of `min_pair_margin_m`"),
          json_field("min_obstacle_clearance_m", &T::min_obstacle_clearance_m, "m", kAlways,
                     "least signed distance of a P to a line or circle obstacle boundary (null when there is none)"),
          json_field("obstacle_clearance", &T::obstacle_clearance, "", kAlways, "per obstacle, its least clearance"),
          json_field("collisions", &T::collisions, "", kAlways,
                     "sign changes of barrier factors (entering a collision), on the true state"),
          json_field("final_V", &T::final_V, "", kAlways,
                     "V = |p|^2 at the end, in the polynomials' own units (null for a scenario without targets: "
                     "`controller.type: external`)"),
          json_field("final_target_distance_m", &T::final_target_distance_m, "m", kAlways,
                     "the verdict's measure at the end: the largest robot's first-order distance to its target set "
                     "(see *Convergence*)"),
          json_field("target_distance_m", &T::target_distance_m, "m", kWhenSet,
                     "each robot's first-order distance to its targets at the end (from robot 1)"),
          json_field("converged", &T::converged, "", kRequired,
                     "completed, and every robot's target distance within the tolerance for the hold time (see "
                     "*Convergence*)"),
          json_field("convergence_tolerance_m", &T::convergence_tolerance_m, "m", kWhenSet,
                     "`timing.convergence_tolerance_m`"),
          json_field("convergence_v_tolerance", &T::convergence_v_tolerance, "", kWhenSet,
                     "summaries written before the verdict in metres only (their `converged` meant V < this); never "
                     "written now"),
          json_field("convergence_hold_s", &T::convergence_hold_s, "s", kWhenSet,
                     "the hold time `converged` needs: 5 % of `timing.duration_s`"),
          json_field("time_to_converge_s", &T::time_to_converge_s, "s", kAlways,
                     "since when every target distance stays within the tolerance (null when not converged)"),
          json_field("mean_speed_mps", &T::mean_speed_mps, "m/s", kAlways,
                     "mean speed of the points P over robots and time (null when nothing moved in time)"),
          json_field("laps", &T::laps, "", kAlways,
                     "signed turns of each P about `metrics.laps_center_m` (counter-clockwise positive)"),
          json_field("laps_per_minute", &T::laps_per_minute, "1/min", kAlways, "`laps` / simulated minutes"),
          json_field("starts_in_jump_set", &T::starts_in_jump_set, "", kWhenSet,
                     "the jump condition already holds at t = 0"),
          json_field("warnings", &T::warnings, "", kAlways, "the feasibility warnings of `hybridnav design`"),
          json_field("control_ticks", &T::control_ticks, "", kWhenSet,
                     "control ticks run (physics and sampled kinematic runs)"),
          json_field("kinematic_integrator", &T::kinematic_integrator, "", kWhenSet,
                     "`sampled` for kinematic runs sampled at the control period"),
          json_group(&T::physics, "physics", "Physics runs add"),
          json_group(&T::safety, "safety filter", "The baseline controllers add"),
      },
      [](const T& s, const JsonPlace& at) {
        if (s.status == RunStatus::Failed && !s.error) at.child("error").fail("missing: a failed run says why");
        if (s.status == RunStatus::Ok && s.error) at.child("error").fail("present although status is \"ok\"");
      }};
  return table;
}

json to_json(const RunSummary& s) { return write_json_object(JsonTable<RunSummary>::get(), s); }

RunSummary from_json(const json& j, const std::string& source) {
  return read_json_object(JsonTable<RunSummary>::get(), j, JsonPlace{source, "", "a run summary"});
}

std::vector<JsonKeyDoc> summary_key_docs() {
  return json_key_docs("`summary.json`: every run", JsonTable<RunSummary>::get());
}

RunSummary read_run_summary(const std::filesystem::path& path) {
  const std::string text = common::read_text_file(path);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw std::runtime_error(path.string() + " is not valid JSON: " + e.what());
  }
  return from_json(j, path.string());
}

std::string summary_text(const RunSummary& summary) { return to_json(summary).dump(2) + "\n"; }

}  // namespace hybridnav::engine
