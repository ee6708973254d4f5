#include "engine/run_summary.hpp"

#include "common/text_file.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace hybridnav::engine {

using nlohmann::json;

const char* to_string(RunMode mode) { return mode == RunMode::Kinematic ? "kinematic" : "physics"; }

const char* to_string(RunStatus status) { return status == RunStatus::Ok ? "ok" : "failed"; }

namespace {

json number_or_null(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json doubles(const std::vector<double>& values) {
  json a = json::array();
  for (double v : values) a.push_back(v);
  return a;
}

const char* kind_name(ClearanceKind k) { return k == ClearanceKind::DistanceM ? "distance_m" : "factor_value"; }

// Reads one JSON object strictly: every key must be taken, with the right type.
class ObjectReader {
 public:
  ObjectReader(const json& j, std::string source, std::string path)
      : j_(j), source_(std::move(source)), path_(std::move(path)) {
    if (!j_.is_object()) fail(path_.empty() ? "" : path_, "is not a JSON object (" + std::string(j_.type_name()) + ")");
  }

  [[noreturn]] void fail(const std::string& key_path, const std::string& message) const {
    throw std::runtime_error(source_ + ": " + (key_path.empty() ? "" : key_path + ": ") + message);
  }
  std::string path_of(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  bool has(const std::string& key) const { return j_.contains(key); }

  // The value of a required key (not null).
  const json& required(const std::string& key) {
    taken_.insert(key);
    const auto it = j_.find(key);
    if (it == j_.end()) fail(path_of(key), "missing (not a run summary?)");
    if (it->is_null()) fail(path_of(key), "is null");
    return *it;
  }
  // The value of an optional key, or nullptr when absent or null.
  const json* optional(const std::string& key) {
    taken_.insert(key);
    const auto it = j_.find(key);
    if (it == j_.end() || it->is_null()) return nullptr;
    return &*it;
  }

  double as_double(const json& v, const std::string& key) const {
    if (!v.is_number()) fail(path_of(key), "must be a number, not " + std::string(v.type_name()));
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(path_of(key), "must be finite");
    return d;
  }
  std::uint64_t as_count(const json& v, const std::string& key) const {
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<std::int64_t>() >= 0)) {
      fail(path_of(key), "must be a non-negative integer");
    }
    return v.get<std::uint64_t>();
  }
  std::int64_t as_int(const json& v, const std::string& key) const {
    if (!v.is_number_integer()) fail(path_of(key), "must be an integer");
    if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX)) {
      fail(path_of(key), "is too large");
    }
    return v.get<std::int64_t>();
  }
  bool as_bool(const json& v, const std::string& key) const {
    if (!v.is_boolean()) fail(path_of(key), "must be true or false");
    return v.get<bool>();
  }
  std::string as_string(const json& v, const std::string& key) const {
    if (!v.is_string()) fail(path_of(key), "must be a string, not " + std::string(v.type_name()));
    return v.get<std::string>();
  }
  const json& as_array(const json& v, const std::string& key) const {
    if (!v.is_array()) fail(path_of(key), "must be a list, not " + std::string(v.type_name()));
    return v;
  }
  std::vector<double> as_doubles(const json& v, const std::string& key) const {
    std::vector<double> out;
    for (std::size_t i = 0; i < as_array(v, key).size(); ++i)
      out.push_back(as_double(v[i], key + "[" + std::to_string(i) + "]"));
    return out;
  }

  double get_double(const std::string& key) { return as_double(required(key), key); }
  std::uint64_t get_count(const std::string& key) { return as_count(required(key), key); }
  std::int64_t get_int(const std::string& key) { return as_int(required(key), key); }
  bool get_bool(const std::string& key) { return as_bool(required(key), key); }
  std::string get_string(const std::string& key) { return as_string(required(key), key); }
  std::optional<double> opt_double(const std::string& key) {
    const json* v = optional(key);
    return v ? std::optional<double>(as_double(*v, key)) : std::nullopt;
  }
  std::optional<std::uint64_t> opt_count(const std::string& key) {
    const json* v = optional(key);
    return v ? std::optional<std::uint64_t>(as_count(*v, key)) : std::nullopt;
  }
  std::optional<std::string> opt_string(const std::string& key) {
    const json* v = optional(key);
    return v ? std::optional<std::string>(as_string(*v, key)) : std::nullopt;
  }
  std::optional<bool> opt_bool(const std::string& key) {
    const json* v = optional(key);
    return v ? std::optional<bool>(as_bool(*v, key)) : std::nullopt;
  }
  // A list of doubles; absent or null: empty.
  std::vector<double> opt_doubles(const std::string& key) {
    const json* v = optional(key);
    return v ? as_doubles(*v, key) : std::vector<double>{};
  }

  // Throws for a key nobody took.
  void check_all_taken() const {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      if (!taken_.count(it.key())) fail(path_of(it.key()), "unknown key (not a field of a run summary)");
    }
  }

  const std::string& source() const { return source_; }

 private:
  const json& j_;
  std::string source_;
  std::string path_;
  std::set<std::string> taken_;
};

constexpr const char* kPhysicsKeys[] = {
    "contacts_robot_robot",   "contacts_robot_obstacle", "max_penetration_m", "too_close_steps", "outside_arena_steps",
    "wheel_over_limit_steps", "saturation_fraction",     "slip_mean_mps",     "slip_max_mps",    "min_body_distance_m",
    "physics_dt_s",           "physics_substeps",        "solver_iterations", "physics_body",    "robustness"};
constexpr const char* kSafetyKeys[] = {"safety_infeasible_ticks", "safety_failed_ticks", "safety_fallback_ticks",
                                       "active_constraints_mean"};

// Whether any of keys is present; if so, all of them must be (named in the error).
template <std::size_t N>
bool group_present(const ObjectReader& r, const char* const (&keys)[N], const char* what) {
  std::string present, missing;
  for (const char* k : keys) {
    if (r.has(k))
      present = present.empty() ? k : present;
    else
      missing += (missing.empty() ? "" : ", ") + std::string(k);
  }
  if (present.empty()) return false;
  if (!missing.empty())
    r.fail(missing, std::string("missing although ") + present + " is there (" + what + " fields come together)");
  return true;
}

// The "robustness" object of a physics summary.
RobustnessSummary read_robustness(const json& j, const std::string& source) {
  ObjectReader r(j, source, "robustness");
  RobustnessSummary out;
  out.contact_model = r.get_string("contact_model");
  if (out.contact_model != "creep" && out.contact_model != "coulomb") {
    r.fail(r.path_of("contact_model"), "\"" + out.contact_model + "\" is not creep or coulomb");
  }
  out.slip_stiffness_N_per_mps = r.opt_double("slip_stiffness_N_per_mps");
  const json& slip = r.as_array(r.required("slip"), "slip");
  for (std::size_t i = 0; i < slip.size(); ++i) {
    ObjectReader w(slip[i], source, "robustness.slip[" + std::to_string(i) + "]");
    WheelSlipStats st;
    st.robot = w.get_count("robot");
    st.slip_ratio_mean = w.get_double("slip_ratio_mean");
    st.slip_ratio_max = w.get_double("slip_ratio_max");
    st.lateral_slip_ratio_mean = w.get_double("lateral_slip_ratio_mean");
    st.lateral_slip_ratio_max = w.get_double("lateral_slip_ratio_max");
    st.samples = w.get_count("samples");
    w.check_all_taken();
    out.slip.push_back(st);
  }
  const json& cal = r.as_array(r.required("calibration"), "calibration");
  for (std::size_t i = 0; i < cal.size(); ++i) {
    ObjectReader c(cal[i], source, "robustness.calibration[" + std::to_string(i) + "]");
    RobotCalibration rc;
    rc.robot = c.get_count("robot");
    rc.left_wheel_radius_m = c.get_double("left_wheel_radius_m");
    rc.right_wheel_radius_m = c.get_double("right_wheel_radius_m");
    rc.axle_length_m = c.get_double("axle_length_m");
    rc.left_wheel_radius_error = c.get_double("left_wheel_radius_error");
    rc.right_wheel_radius_error = c.get_double("right_wheel_radius_error");
    rc.axle_length_error = c.get_double("axle_length_error");
    c.check_all_taken();
    out.calibration.push_back(rc);
  }
  const json& pushes = r.as_array(r.required("pushes"), "pushes");
  for (std::size_t i = 0; i < pushes.size(); ++i) {
    const std::string at = "robustness.pushes[" + std::to_string(i) + "]";
    ObjectReader q(pushes[i], source, at);
    PushRecord pr;
    pr.t_s = q.get_double("t_s");
    pr.robot = q.get_count("robot");
    const std::vector<double> imp = q.as_doubles(q.required("impulse_Ns"), "impulse_Ns");
    if (imp.size() != 2) q.fail(q.path_of("impulse_Ns"), "must be [x, y]");
    pr.impulse_x_Ns = imp[0];
    pr.impulse_y_Ns = imp[1];
    const std::string kind = q.get_string("kind");
    if (kind != "random" && kind != "scripted") q.fail(q.path_of("kind"), "\"" + kind + "\" is not random or scripted");
    pr.random = kind == "random";
    q.check_all_taken();
    out.pushes.push_back(pr);
  }
  if (r.get_count("push_count") != out.pushes.size())
    r.fail(r.path_of("push_count"), "does not match the pushes listed");
  r.check_all_taken();
  return out;
}
}  // namespace

json to_json(const RunSummary& s) {
  json j = json::object();
  j["scenario"] = s.scenario;
  j["scenario_file"] = s.scenario_file;
  j["mode"] = to_string(s.mode);
  if (s.controller) j["controller"] = std::string(controller::to_string(*s.controller));
  j["seed"] = s.seed;
  j["status"] = to_string(s.status);
  if (s.error) j["error"] = *s.error;
  if (s.failure_stage) j["failure_stage"] = *s.failure_stage;
  j["robots"] = s.robots;
  j["sim_time_s"] = s.sim_time_s;
  j["wall_time_s"] = s.wall_time_s;
  j["real_time_factor"] = s.real_time_factor;
  json jumps = json::array();
  for (const auto& r : s.jumps) {
    jumps.push_back(
        {{"t_s", r.t_s}, {"k_before", doubles(r.k_before)}, {"k_after", doubles(r.k_after)}, {"xi_empty", r.xi_empty}});
  }
  j["jumps"] = jumps;
  j["jump_count"] = s.jump_count;
  j["min_pair_distance_m"] = number_or_null(s.min_pair_distance_m);
  j["min_pair_margin_m"] = number_or_null(s.min_pair_margin_m);
  if (s.min_pair_margin) {
    j["min_pair_margin"] = {{"robots", {s.min_pair_margin->robot_a, s.min_pair_margin->robot_b}},
                            {"t_s", s.min_pair_margin->t_s}};
  }
  j["min_obstacle_clearance_m"] = number_or_null(s.min_obstacle_clearance_m);
  json clearances = json::array();
  for (const auto& c : s.obstacle_clearance) {
    clearances.push_back({{"obstacle", c.obstacle},
                          {"kind", kind_name(c.kind)},
                          {"min", number_or_null(c.min)},
                          {"robot", c.robot},
                          {"t_s", c.t_s}});
  }
  j["obstacle_clearance"] = clearances;
  j["collisions"] = s.collisions ? json(*s.collisions) : json(nullptr);
  j["final_V"] = number_or_null(s.final_V);
  j["final_target_distance_m"] = number_or_null(s.final_target_distance_m);
  if (!s.target_distance_m.empty()) j["target_distance_m"] = doubles(s.target_distance_m);
  j["converged"] = s.converged;
  if (s.convergence_tolerance_m) j["convergence_tolerance_m"] = *s.convergence_tolerance_m;
  if (s.convergence_v_tolerance) j["convergence_v_tolerance"] = *s.convergence_v_tolerance;
  if (s.convergence_hold_s) j["convergence_hold_s"] = *s.convergence_hold_s;
  j["time_to_converge_s"] = number_or_null(s.time_to_converge_s);
  j["mean_speed_mps"] = number_or_null(s.mean_speed_mps);
  j["laps"] = doubles(s.laps);
  j["laps_per_minute"] = doubles(s.laps_per_minute);
  if (s.starts_in_jump_set) j["starts_in_jump_set"] = *s.starts_in_jump_set;
  j["warnings"] = s.warnings;
  if (s.control_ticks) j["control_ticks"] = *s.control_ticks;
  if (s.kinematic_integrator) j["kinematic_integrator"] = *s.kinematic_integrator;
  if (s.physics) {
    const PhysicsSummary& p = *s.physics;
    j["contacts_robot_robot"] = p.contacts_robot_robot;
    j["contacts_robot_obstacle"] = p.contacts_robot_obstacle;
    j["max_penetration_m"] = p.max_penetration_m;
    j["too_close_steps"] = p.too_close_steps;
    j["outside_arena_steps"] = p.outside_arena_steps;
    j["wheel_over_limit_steps"] = p.wheel_over_limit_steps;
    j["saturation_fraction"] = p.saturation_fraction;
    j["slip_mean_mps"] = p.slip_mean_mps;
    j["slip_max_mps"] = p.slip_max_mps;
    j["min_body_distance_m"] = number_or_null(p.min_body_distance_m);
    if (p.min_body_distance) {
      j["min_body_distance"] = {{"kind", p.min_body_distance->robot_robot ? "robot_robot" : "robot_obstacle"},
                                {"robot", p.min_body_distance->robot},
                                {"other", p.min_body_distance->other}};
    }
    j["physics_dt_s"] = p.physics_dt_s;
    j["physics_substeps"] = p.physics_substeps;
    j["solver_iterations"] = p.solver_iterations;
    j["physics_body"] = p.physics_body;
    const RobustnessSummary& rb = p.robustness;
    json r;
    r["contact_model"] = rb.contact_model;
    if (rb.slip_stiffness_N_per_mps) r["slip_stiffness_N_per_mps"] = *rb.slip_stiffness_N_per_mps;
    r["slip"] = json::array();
    for (const auto& w : rb.slip) {
      r["slip"].push_back({{"robot", w.robot},
                           {"slip_ratio_mean", w.slip_ratio_mean},
                           {"slip_ratio_max", w.slip_ratio_max},
                           {"lateral_slip_ratio_mean", w.lateral_slip_ratio_mean},
                           {"lateral_slip_ratio_max", w.lateral_slip_ratio_max},
                           {"samples", w.samples}});
    }
    r["calibration"] = json::array();
    for (const auto& c : rb.calibration) {
      r["calibration"].push_back({{"robot", c.robot},
                                  {"left_wheel_radius_m", c.left_wheel_radius_m},
                                  {"right_wheel_radius_m", c.right_wheel_radius_m},
                                  {"axle_length_m", c.axle_length_m},
                                  {"left_wheel_radius_error", c.left_wheel_radius_error},
                                  {"right_wheel_radius_error", c.right_wheel_radius_error},
                                  {"axle_length_error", c.axle_length_error}});
    }
    r["pushes"] = json::array();
    for (const auto& q : rb.pushes) {
      r["pushes"].push_back({{"t_s", q.t_s},
                             {"robot", q.robot},
                             {"impulse_Ns", {q.impulse_x_Ns, q.impulse_y_Ns}},
                             {"kind", q.random ? "random" : "scripted"}});
    }
    r["push_count"] = rb.pushes.size();
    j["robustness"] = r;
  }
  if (s.safety) {
    j["safety_infeasible_ticks"] = s.safety->safety_infeasible_ticks;
    j["safety_failed_ticks"] = s.safety->safety_failed_ticks;
    j["safety_fallback_ticks"] = s.safety->safety_fallback_ticks;
    j["active_constraints_mean"] = s.safety->active_constraints_mean;
  }
  return j;
}

RunSummary from_json(const json& j, const std::string& source) {
  ObjectReader r(j, source, "");
  RunSummary s;
  // The keys every summary has, first: a file without them is not a run summary.
  const std::string status = r.get_string("status");
  if (status == "ok")
    s.status = RunStatus::Ok;
  else if (status == "failed")
    s.status = RunStatus::Failed;
  else
    r.fail("status", "\"" + status + "\" is not a run status (\"ok\" or \"failed\")");
  s.scenario = r.get_string("scenario");
  s.scenario_file = r.get_string("scenario_file");
  const std::string mode = r.get_string("mode");
  if (mode == "kinematic")
    s.mode = RunMode::Kinematic;
  else if (mode == "physics")
    s.mode = RunMode::Physics;
  else
    r.fail("mode", "\"" + mode + "\" is not a mode (\"kinematic\" or \"physics\")");
  if (const auto c = r.opt_string("controller")) {
    bool known = false;
    for (auto t : {controller::ControllerType::Hybrid, controller::ControllerType::BarrierCertificate,
                   controller::ControllerType::Orca, controller::ControllerType::External}) {
      if (*c == controller::to_string(t)) {
        s.controller = t;
        known = true;
      }
    }
    if (!known)
      r.fail("controller", "\"" + *c + "\" is not a controller (hybrid, barrier_certificate, orca or external)");
  }
  s.seed = r.get_count("seed");
  s.error = r.opt_string("error");
  if (s.status == RunStatus::Failed && !s.error) r.fail("error", "missing: a failed run says why");
  if (s.status == RunStatus::Ok && s.error) r.fail("error", "present although status is \"ok\"");
  s.failure_stage = r.opt_string("failure_stage");
  s.robots = r.get_count("robots");
  s.sim_time_s = r.get_double("sim_time_s");
  s.wall_time_s = r.get_double("wall_time_s");
  s.real_time_factor = r.get_double("real_time_factor");
  {
    const json& jumps = r.as_array(r.required("jumps"), "jumps");
    for (std::size_t i = 0; i < jumps.size(); ++i) {
      ObjectReader jr(jumps[i], source, "jumps[" + std::to_string(i) + "]");
      JumpRecord rec;
      rec.t_s = jr.get_double("t_s");
      rec.k_before = jr.as_doubles(jr.required("k_before"), "k_before");
      rec.k_after = jr.as_doubles(jr.required("k_after"), "k_after");
      rec.xi_empty = jr.get_bool("xi_empty");
      jr.check_all_taken();
      s.jumps.push_back(std::move(rec));
    }
  }
  s.jump_count = r.get_count("jump_count");
  s.min_pair_distance_m = r.opt_double("min_pair_distance_m");
  s.min_pair_margin_m = r.opt_double("min_pair_margin_m");
  if (const json* m = r.optional("min_pair_margin")) {
    ObjectReader mr(*m, source, "min_pair_margin");
    const json& robots = mr.as_array(mr.required("robots"), "robots");
    if (robots.size() != 2) mr.fail("min_pair_margin.robots", "must list two robots");
    PairMarginAt at;
    at.robot_a = mr.as_count(robots[0], "robots[0]");
    at.robot_b = mr.as_count(robots[1], "robots[1]");
    at.t_s = mr.get_double("t_s");
    mr.check_all_taken();
    s.min_pair_margin = at;
  }
  s.min_obstacle_clearance_m = r.opt_double("min_obstacle_clearance_m");
  if (const json* list = r.optional("obstacle_clearance")) {
    r.as_array(*list, "obstacle_clearance");
    for (std::size_t i = 0; i < list->size(); ++i) {
      ObjectReader cr((*list)[i], source, "obstacle_clearance[" + std::to_string(i) + "]");
      ObstacleClearance c;
      c.obstacle = cr.get_string("obstacle");
      const std::string kind = cr.get_string("kind");
      if (kind == "distance_m")
        c.kind = ClearanceKind::DistanceM;
      else if (kind == "factor_value")
        c.kind = ClearanceKind::FactorValue;
      else
        cr.fail(cr.path_of("kind"), "\"" + kind + "\" is not distance_m or factor_value");
      c.min = cr.opt_double("min");
      c.robot = cr.get_count("robot");
      c.t_s = cr.get_double("t_s");
      cr.check_all_taken();
      s.obstacle_clearance.push_back(std::move(c));
    }
  }
  s.collisions = r.opt_count("collisions");
  s.final_V = r.opt_double("final_V");
  s.final_target_distance_m = r.opt_double("final_target_distance_m");
  s.target_distance_m = r.opt_doubles("target_distance_m");
  s.converged = r.get_bool("converged");
  s.convergence_tolerance_m = r.opt_double("convergence_tolerance_m");
  s.convergence_v_tolerance = r.opt_double("convergence_v_tolerance");
  s.convergence_hold_s = r.opt_double("convergence_hold_s");
  s.time_to_converge_s = r.opt_double("time_to_converge_s");
  s.mean_speed_mps = r.opt_double("mean_speed_mps");
  s.laps = r.opt_doubles("laps");
  s.laps_per_minute = r.opt_doubles("laps_per_minute");
  s.starts_in_jump_set = r.opt_bool("starts_in_jump_set");
  if (const json* w = r.optional("warnings")) {
    r.as_array(*w, "warnings");
    for (std::size_t i = 0; i < w->size(); ++i)
      s.warnings.push_back(r.as_string((*w)[i], "warnings[" + std::to_string(i) + "]"));
  }
  s.control_ticks = r.opt_count("control_ticks");
  s.kinematic_integrator = r.opt_string("kinematic_integrator");
  if (group_present(r, kPhysicsKeys, "physics")) {
    PhysicsSummary p;
    p.contacts_robot_robot = r.get_count("contacts_robot_robot");
    p.contacts_robot_obstacle = r.get_count("contacts_robot_obstacle");
    p.max_penetration_m = r.get_double("max_penetration_m");
    p.too_close_steps = r.get_count("too_close_steps");
    p.outside_arena_steps = r.get_count("outside_arena_steps");
    p.wheel_over_limit_steps = r.get_count("wheel_over_limit_steps");
    p.saturation_fraction = r.get_double("saturation_fraction");
    p.slip_mean_mps = r.get_double("slip_mean_mps");
    p.slip_max_mps = r.get_double("slip_max_mps");
    p.min_body_distance_m = r.opt_double("min_body_distance_m");
    if (const json* m = r.optional("min_body_distance")) {
      ObjectReader mr(*m, source, "min_body_distance");
      BodyDistanceAt at;
      const std::string kind = mr.get_string("kind");
      if (kind != "robot_robot" && kind != "robot_obstacle") {
        mr.fail(mr.path_of("kind"), "\"" + kind + "\" is not robot_robot or robot_obstacle");
      }
      at.robot_robot = kind == "robot_robot";
      at.robot = mr.get_count("robot");
      at.other = mr.get_string("other");
      mr.check_all_taken();
      p.min_body_distance = at;
    }
    p.physics_dt_s = r.get_double("physics_dt_s");
    p.physics_substeps = r.get_int("physics_substeps");
    p.solver_iterations = r.get_int("solver_iterations");
    p.physics_body = r.get_string("physics_body");
    if (p.physics_body != "multibody" && p.physics_body != "rigid" && p.physics_body != "planar") {
      r.fail("physics_body", "\"" + p.physics_body + "\" is not multibody, rigid or planar");
    }
    p.robustness = read_robustness(r.required("robustness"), source);
    s.physics = p;
  } else if (r.has("min_body_distance")) {
    r.fail("min_body_distance", "present without the physics fields");
  }
  if (group_present(r, kSafetyKeys, "safety filter")) {
    SafetySummary f;
    f.safety_infeasible_ticks = r.get_count("safety_infeasible_ticks");
    f.safety_failed_ticks = r.get_count("safety_failed_ticks");
    f.safety_fallback_ticks = r.get_count("safety_fallback_ticks");
    f.active_constraints_mean = r.get_double("active_constraints_mean");
    s.safety = f;
  }
  r.check_all_taken();
  return s;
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
