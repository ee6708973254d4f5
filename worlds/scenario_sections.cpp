#include "worlds/scenario_sections.hpp"

#include "common/image_limits.hpp"
#include "common/number_text.hpp"
#include "worlds/obstacle_distance.hpp"
#include "worlds/scenario_field_io.hpp"
#include "worlds/scenario_loader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

namespace hybridnav::worlds {

using controller::Polynomial;
using controller::Rational;
using controller::VariableSet;

namespace {

// gamma1, gamma2 (positive) and chi[i] (any sign): {min, max, initial, weight, target}.
void read_parameter(StrictYamlReader& r, const YAML::Node& n, const std::string& path, controller::ParameterRange& out,
                    bool positive_values) {
  if (!read_fields(r, n, path, parameter_fields(), out)) return;
  bool ok = true;
  if (positive_values) {
    for (const char* key : {"min", "max", "initial"}) {
      const YAML::Node v = StrictYamlReader::get(n, key);
      const double value = std::string_view(key) == "min"   ? out.min
                           : std::string_view(key) == "max" ? out.max
                                                            : out.initial;
      if (v.IsDefined() && !(value > 0)) {
        r.error(v, child_path(path, key), positive().violation(value));
        ok = false;
      }
    }
  }
  if (!ok) return;
  if (out.min > out.max) {
    r.error(n, path,
            "min " + common::yaml_float_text(out.min) + " is larger than max " + common::yaml_float_text(out.max));
  } else if (out.initial < out.min || out.initial > out.max) {
    r.error(n, path,
            "initial " + common::yaml_float_text(out.initial) + " lies outside [min, max] = [" +
                common::yaml_float_text(out.min) + ", " + common::yaml_float_text(out.max) + "]");
  }
}

// The fields of a robot (or of robot_defaults) and its body.
void read_robot(StrictYamlReader& r, const YAML::Node& n, const std::string& path,
                const FieldTable<ScenarioRobot>& table, ScenarioRobot& robot) {
  if (!read_fields(r, n, path, table, robot)) return;
  const YAML::Node b = StrictYamlReader::get(n, "body");
  if (b.IsDefined()) read_fields(r, b, child_path(path, "body"), body_fields(), robot.body);
}

void read_robots(StrictYamlReader& r, const YAML::Node& root, Scenario& s) {
  ScenarioRobot defaults;
  const YAML::Node d = StrictYamlReader::get(root, "robot_defaults");
  if (d.IsDefined()) read_robot(r, d, "robot_defaults", robot_default_fields(), defaults);
  const YAML::Node list = StrictYamlReader::get(root, "robots");
  if (!list.IsDefined()) return;  // reported as missing by the caller
  if (!r.check_list(list, "robots")) return;
  if (list.size() == 0) {
    r.error(list, "robots", "the scenario needs at least one robot");
    return;
  }
  if (list.size() > 1000) {
    r.error(list, "robots", "at most 1000 robots are supported, got " + std::to_string(list.size()));
    return;
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    ScenarioRobot robot = defaults;
    read_robot(r, list[i], item_path("robots", i), robot_fields(), robot);
    s.robots.push_back(robot);
  }
}

void read_patrol(StrictYamlReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node list = StrictYamlReader::get(root, "patrol");
  if (!list.IsDefined() || !r.check_list(list, "patrol")) return;
  const VariableSet xy = VariableSet::planar();
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node n = list[i];
    const std::string path = item_path("patrol", i);
    ScenarioPatrol spec;
    if (!read_fields(r, n, path, patrol_fields(), spec)) continue;
    const YAML::Node robots = StrictYamlReader::get(n, "robots");
    const std::string rpath = child_path(path, "robots");
    if (robots.IsDefined()) {
      if (robots.IsScalar() && robots.Scalar() == "all") {
        r.remember(rpath, robots);
        for (std::size_t k = 0; k < s.robots.size(); ++k) spec.robots.push_back(k);
      } else if (r.check_list(robots, rpath)) {
        std::set<std::size_t> seen;
        for (std::size_t k = 0; k < robots.size(); ++k) {
          const YAML::Node rn = robots[k];
          const std::string ipath = item_path(rpath, k);
          long long idx = 0;
          if (!rn.IsScalar() || rn.Tag() == "!") {
            r.error(rn, ipath,
                    "expected a robot number (1 to " + std::to_string(s.robots.size()) + "), got " + type_name(rn));
            continue;
          }
          const std::string& t = rn.Scalar();
          const auto res = std::from_chars(t.data(), t.data() + t.size(), idx);
          if (t.empty() || res.ec != std::errc() || res.ptr != t.data() + t.size() || idx < 1 ||
              static_cast<std::size_t>(idx) > s.robots.size()) {
            r.error(rn, ipath,
                    "expected a robot number from 1 to " + std::to_string(s.robots.size()) + ", got '" + t + "'");
            continue;
          }
          if (!seen.insert(static_cast<std::size_t>(idx - 1)).second) {
            r.error(rn, ipath, "robot " + t + " is listed twice");
            continue;
          }
          spec.robots.push_back(static_cast<std::size_t>(idx - 1));
        }
      }
    }
    const YAML::Node polys = StrictYamlReader::get(n, "polynomials");
    const std::string ppath = child_path(path, "polynomials");
    if (polys.IsDefined()) {
      if (polys.IsScalar()) {
        if (auto p = r.polynomial(polys, ppath, xy)) spec.polynomials.push_back(*p);
      } else if (r.check_list(polys, ppath)) {
        if (polys.size() == 0) r.error(polys, ppath, "needs at least one polynomial");
        for (std::size_t k = 0; k < polys.size(); ++k) {
          if (auto p = r.polynomial(polys[k], item_path(ppath, k), xy)) spec.polynomials.push_back(*p);
        }
      }
    }
    for (const auto& p : spec.polynomials) {
      if (p.polynomial.is_constant()) {
        r.error(polys, ppath, "polynomial '" + p.text + "' is a constant: it describes no curve");
      }
    }
    s.patrol.push_back(spec);
  }
}

void read_formation(StrictYamlReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node list = StrictYamlReader::get(root, "formation");
  if (!list.IsDefined() || !r.check_list(list, "formation")) return;
  const VariableSet vars = VariableSet::agents(s.robots.size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = item_path("formation", i);
    if (auto p = r.polynomial(list[i], path, vars)) {
      if (p->polynomial.is_constant()) {
        r.error(list[i], path, "polynomial '" + p->text + "' is a constant: it constrains nothing");
      }
      s.formation.push_back(*p);
    }
  }
}

void read_geometry(StrictYamlReader& r, const YAML::Node& n, const std::string& path, ObstacleGeometry& g) {
  if (!read_fields(r, n, path, geometry_fields(), g)) return;
  using K = ObstacleGeometry::Kind;
  auto need = [&](const char* key, const char* kind) {
    if (!r.present(n, key)) r.error(n, path, std::string("a ") + kind + " needs '" + key + "'");
  };
  auto forbid = [&](const char* key, const char* kind) {
    if (r.present(n, key)) {
      r.error(StrictYamlReader::get(n, key), child_path(path, key),
              std::string("'") + key + "' does not apply to a " + kind);
    }
  };
  switch (g.kind) {
    case K::Box:
      need("size_m", "box");
      forbid("radius_m", "box");
      forbid("radii_m", "box");
      break;
    case K::Disc:
      need("radius_m", "disc");
      forbid("size_m", "disc");
      forbid("radii_m", "disc");
      break;
    case K::Ellipse:
      need("radii_m", "ellipse");
      forbid("size_m", "ellipse");
      forbid("radius_m", "ellipse");
      break;
    case K::None:
      break;
  }
  if (g.kind != K::None) r.require(n, path, "center_m");
}

void read_obstacles(StrictYamlReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node list = StrictYamlReader::get(root, "obstacles");
  if (!list.IsDefined() || !r.check_list(list, "obstacles")) return;
  const VariableSet xy = VariableSet::planar();
  std::map<std::string, std::size_t> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node n = list[i];
    const std::string path = item_path("obstacles", i);
    ScenarioObstacle o;
    o.name = "obstacle " + std::to_string(i + 1);
    if (!read_fields(r, n, path, obstacle_fields(), o)) continue;
    const YAML::Node b = StrictYamlReader::get(n, "boundary");
    if (b.IsDefined()) {
      if (auto p = r.polynomial(b, child_path(path, "boundary"), xy)) {
        o.boundary = *p;
        if (o.boundary.polynomial.is_constant()) {
          r.error(b, child_path(path, "boundary"), "a constant boundary describes no obstacle");
        }
      }
    }
    const YAML::Node g = StrictYamlReader::get(n, "geometry");
    if (g.IsDefined()) read_geometry(r, g, child_path(path, "geometry"), o.geometry);
    const auto [it, inserted] = names.emplace(o.name, i);
    if (!inserted) {
      r.error(n, child_path(path, "name"),
              "name '" + o.name + "' is already used by obstacles[" + std::to_string(it->second + 1) + "]");
    }
    s.obstacles.push_back(o);
  }
}

std::vector<std::vector<PolynomialText>> read_poly_matrix(StrictYamlReader& r, const YAML::Node& n,
                                                          const std::string& path, const VariableSet& vars) {
  std::vector<std::vector<PolynomialText>> rows;
  if (!r.check_list(n, path)) return rows;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string rp = item_path(path, i);
    std::vector<PolynomialText> row;
    const YAML::Node rn = n[i];
    if (!r.check_list(rn, rp)) {
      rows.push_back(row);
      continue;
    }
    for (std::size_t j = 0; j < rn.size(); ++j) {
      auto p = r.polynomial(rn[j], item_path(rp, j), vars);
      row.push_back(p ? *p : PolynomialText{"0", Polynomial()});
    }
    rows.push_back(row);
  }
  return rows;
}

void read_weight_matrix(StrictYamlReader& r, const YAML::Node& n, const std::string& path, std::size_t n_robots,
                        WeightMatrixSettings& w) {
  r.remember(path, n);
  using K = WeightMatrixSettings::Kind;
  if (n.IsScalar()) {
    if (n.Scalar() == "identity") {
      w.kind = K::Identity;
      return;
    }
    if (auto q = r.rational(n, path)) {
      if (*q <= 0) r.error(n, path, "a scalar W must be positive");
      w.kind = K::Scalar;
      w.values = {*q};
    }
    return;
  }
  if (!r.check_map(n, path, Keys{"diagonal", "agent_blocks", "full"})) return;
  if (n.size() != 1) {
    r.error(n, path, "give exactly one of 'diagonal', 'agent_blocks' or 'full'");
    return;
  }
  const std::string key = n.begin()->first.Scalar();
  const YAML::Node v = n.begin()->second;
  const std::string vp = child_path(path, key);
  auto read_list = [&](const YAML::Node& list, const std::string& lp, std::size_t expected) {
    std::vector<Rational> out;
    if (!r.check_list(list, lp)) return out;
    if (list.size() != expected) {
      r.error(list, lp, "expected " + std::to_string(expected) + " entries, got " + std::to_string(list.size()));
      return out;
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      auto q = r.rational(list[i], item_path(lp, i));
      out.push_back(q ? *q : Rational(0));
    }
    return out;
  };
  auto read_square = [&](std::size_t dim) {
    std::vector<Rational> out;
    if (!r.check_list(v, vp)) return out;
    if (v.size() != dim) {
      r.error(v, vp, "expected " + std::to_string(dim) + " rows, got " + std::to_string(v.size()));
      return out;
    }
    for (std::size_t i = 0; i < dim; ++i) {
      auto row = read_list(v[i], item_path(vp, i), dim);
      if (row.size() != dim) return std::vector<Rational>{};
      out.insert(out.end(), row.begin(), row.end());
    }
    return out;
  };
  if (key == "diagonal") {
    w.kind = K::Diagonal;
    w.values = read_list(v, vp, 2 * n_robots);
    for (const auto& q : w.values) {
      if (q <= 0) {
        r.error(v, vp, "diagonal entries of W must be positive");
        break;
      }
    }
  } else if (key == "agent_blocks") {
    w.kind = K::AgentBlocks;
    w.values = read_square(n_robots);
  } else if (key == "full") {
    w.kind = K::Full;
    w.values = read_square(2 * n_robots);
  }
}

// controller.explicit: g, and f_b with Lambda (both or neither: then from the closed form). The
// sizes are checked against the robots and, when the targets read without errors, against their
// count (a refused polynomial would only make the expected size wrong).
void read_explicit(StrictYamlReader& r, const YAML::Node& e, const Scenario& s, bool targets_ok,
                   ExplicitDesignSettings& d) {
  const std::string ep = "controller.explicit";
  if (!r.check_map(e, ep, Keys{"f_b", "g", "Lambda"})) return;
  r.require(e, ep, "g");
  const bool has_fb = r.present(e, "f_b");
  const bool has_lambda = r.present(e, "Lambda");
  if (has_fb != has_lambda) {
    const char* given = has_fb ? "f_b" : "Lambda";
    r.error(StrictYamlReader::get(e, given), child_path(ep, given),
            std::string("give f_b and Lambda together, or neither (then both come from the closed form with W)"));
  }
  const VariableSet vars = VariableSet::agents(s.robots.size());
  const std::size_t n_state = 2 * s.robots.size();
  if (auto fb = StrictYamlReader::get(e, "f_b"); fb.IsDefined() && r.check_list(fb, ep + ".f_b")) {
    if (fb.size() != n_state) {
      r.error(fb, ep + ".f_b",
              "expected " + std::to_string(n_state) + " entries (2 per robot), got " + std::to_string(fb.size()));
    }
    for (std::size_t i = 0; i < fb.size(); ++i) {
      auto p = r.polynomial(fb[i], item_path(ep + ".f_b", i), vars);
      d.f_b.push_back(p ? *p : PolynomialText{"0", Polynomial()});
    }
  }
  if (auto g = StrictYamlReader::get(e, "g"); g.IsDefined()) {
    d.g = read_poly_matrix(r, g, ep + ".g", vars);
    if (g.IsSequence() && d.g.size() != n_state) {
      r.error(g, ep + ".g",
              "expected " + std::to_string(n_state) + " rows (2 per robot), got " + std::to_string(d.g.size()));
    }
    for (std::size_t i = 1; i < d.g.size(); ++i) {
      if (d.g[i].size() != d.g[0].size()) {
        r.error(g[i], item_path(ep + ".g", i),
                "has " + std::to_string(d.g[i].size()) + " columns, row 1 has " + std::to_string(d.g[0].size()));
      }
    }
  }
  if (auto l = StrictYamlReader::get(e, "Lambda"); l.IsDefined()) {
    const std::size_t s_count = target_polynomial_count(s);
    d.lambda = read_poly_matrix(r, l, ep + ".Lambda", vars);
    if (l.IsSequence() && targets_ok) {
      bool square = d.lambda.size() == s_count;
      for (const auto& row : d.lambda) square = square && row.size() == s_count;
      if (!square) {
        r.error(l, ep + ".Lambda",
                "expected a " + std::to_string(s_count) + " x " + std::to_string(s_count) +
                    " matrix (one row and column per target polynomial)");
      }
    }
  }
}

void read_local_barrier(StrictYamlReader& r, const YAML::Node& lb, LocalBarrierScenarioSettings& out) {
  const std::string lp = "controller.local_barrier";
  if (!read_fields(r, lb, lp, local_barrier_fields(), out)) return;
  const YAML::Node od = StrictYamlReader::get(lb, "obstacle_delta");
  if (!od.IsDefined()) return;
  // Keys are obstacle names, checked against the obstacles once they are read.
  const std::string odp = lp + ".obstacle_delta";
  if (!od.IsMap()) {
    r.error(od, odp, "expected a map from obstacle names to deltas, got " + type_name(od));
    return;
  }
  std::vector<std::string_view> keys;
  for (auto it = od.begin(); it != od.end(); ++it) {
    if (it->first.IsScalar()) keys.push_back(it->first.Scalar());
  }
  if (!r.check_map(od, odp, keys)) return;
  for (auto it = od.begin(); it != od.end(); ++it) {
    if (!it->first.IsScalar()) continue;
    const std::string name = it->first.Scalar();
    double v = 0.0;
    if (r.number(od, odp, name, v, {NumberRule::Kind::Positive})) out.obstacle_delta[name] = v;
    r.remember(odp + "." + name, it->first);  // a wrong name is reported at the name
  }
}

void read_controller(StrictYamlReader& r, const YAML::Node& root, Scenario& s, bool targets_ok) {
  const YAML::Node n = StrictYamlReader::get(root, "controller");
  if (!n.IsDefined()) return;
  ControllerSettings& c = s.controller;
  if (!read_fields(r, n, "controller", controller_fields(), c)) return;
  if (auto m = StrictYamlReader::get(n, "si_to_uni"); m.IsDefined()) {
    read_fields(r, m, "controller.si_to_uni", si_to_uni_fields(), c.baseline);
  }
  if (auto b = StrictYamlReader::get(n, "barrier_certificate"); b.IsDefined()) {
    read_fields(r, b, "controller.barrier_certificate", barrier_certificate_fields(), c.barrier_certificate);
  }
  if (auto o = StrictYamlReader::get(n, "orca"); o.IsDefined())
    read_fields(r, o, "controller.orca", orca_fields(), c.orca);
  if (auto lb = StrictYamlReader::get(n, "local_barrier"); lb.IsDefined()) read_local_barrier(r, lb, c.local_barrier);
  controller::HybridSettings& h = c.hybrid;
  if (auto g = StrictYamlReader::get(n, "gamma1"); g.IsDefined())
    read_parameter(r, g, "controller.gamma1", h.gamma1, true);
  if (auto g = StrictYamlReader::get(n, "gamma2"); g.IsDefined())
    read_parameter(r, g, "controller.gamma2", h.gamma2, true);
  if (auto chi = StrictYamlReader::get(n, "chi"); chi.IsDefined() && r.check_list(chi, "controller.chi")) {
    for (std::size_t i = 0; i < chi.size(); ++i) {
      controller::ParameterRange p{-1e3, 1e3, 1.0, 1.0, 1.0};
      read_parameter(r, chi[i], item_path("controller.chi", i), p, false);
      h.chi.push_back(p);
    }
  }
  if (auto b = StrictYamlReader::get(n, "b_min"); b.IsDefined()) {
    r.remember("controller.b_min", b);
    if (b.IsScalar() && (b.Scalar() == "initial" || b.Scalar() == "target")) {
      h.b_min_choice = b.Scalar() == "initial" ? controller::BMinChoice::Initial : controller::BMinChoice::Target;
    } else if (b.IsScalar() && !r.is_quoted(b)) {
      if (auto v = r.parse_double(b, "controller.b_min")) {
        if (r.check_rule(b, "controller.b_min", *v, {NumberRule::Kind::Positive})) {
          h.b_min_choice = controller::BMinChoice::Value;
          h.b_min_value = *v;
        }
      }
    } else {
      r.error(b, "controller.b_min", "expected 'initial', 'target' or a positive number, got " + type_name(b));
    }
  }
  if (auto w = StrictYamlReader::get(n, "W"); w.IsDefined()) {
    read_weight_matrix(r, w, "controller.W", s.robots.size(), c.weight_matrix);
  }
  if (auto e = StrictYamlReader::get(n, "explicit"); e.IsDefined()) {
    ExplicitDesignSettings d;
    read_explicit(r, e, s, targets_ok, d);
    c.explicit_design = d;
  }
}

// controller.local_barrier.obstacle_delta names obstacles, which are read after the controller.
void check_obstacle_delta_names(StrictYamlReader& r, const Scenario& s) {
  std::vector<std::string> names;
  for (const auto& o : s.obstacles) names.push_back(o.name);
  const std::vector<std::string_view> allowed(names.begin(), names.end());
  for (const auto& [name, v] : s.controller.local_barrier.obstacle_delta) {
    if (std::find(names.begin(), names.end(), name) != names.end()) continue;
    const std::string path = "controller.local_barrier.obstacle_delta." + name;
    r.error(r.location(path), path, "no obstacle is named '" + name + "'" + did_you_mean(name, allowed));
  }
}

void read_timing(StrictYamlReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node n = StrictYamlReader::get(root, "timing");
  if (!n.IsDefined()) return;
  const std::string path = "timing";
  TimingSettings& t = s.timing;
  if (!read_fields(r, n, path, timing_fields(), t)) return;
  // The profile sets the defaults of the substeps and solver iterations; explicit keys win.
  const bool reference = t.physics_profile == PhysicsProfile::Reference;
  if (!r.present(n, "physics_substeps")) t.physics_substeps = reference ? kReferenceSubsteps : kFastSubsteps;
  if (!r.present(n, "solver_iterations")) {
    t.solver_iterations = reference ? kReferenceSolverIterations : kFastSolverIterations;
  }
  if (!r.present(n, "output_period_s")) t.output_period_s = t.control_period_s;
  double dt = 0.0;
  if (r.number(n, path, "physics_dt_s", dt, {NumberRule::Kind::Positive})) {
    if (r.present(n, "physics_substeps")) {
      r.error(StrictYamlReader::get(n, "physics_dt_s"), "timing.physics_dt_s",
              "give either physics_dt_s or physics_substeps, not both");
    } else {
      const double ratio = t.control_period_s / dt;
      const double whole = std::round(ratio);
      if (whole < 1 || std::abs(ratio - whole) > 1e-9 * ratio) {
        r.error(StrictYamlReader::get(n, "physics_dt_s"), "timing.physics_dt_s",
                common::yaml_float_text(dt) + " s does not divide control_period_s " +
                    common::yaml_float_text(t.control_period_s) + " s a whole number of times (ratio " +
                    common::yaml_float_text(ratio) + ")");
      } else {
        t.physics_substeps = static_cast<int>(whole);
      }
    }
  }
  if (t.control_period_s > t.duration_s) {
    r.error(n, path,
            "control_period_s " + common::yaml_float_text(t.control_period_s) + " is longer than duration_s " +
                common::yaml_float_text(t.duration_s));
  }
  if (t.duration_s / t.control_period_s > 1e8) {
    r.error(n, path, "duration_s / control_period_s exceeds 1e8 ticks");
  }
}

void read_noise(StrictYamlReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node n = StrictYamlReader::get(root, "noise");
  if (!n.IsDefined()) return;
  if (!read_fields(r, n, "noise", noise_fields(), s.noise)) return;
  if (s.noise.pushes.rate_per_s > 0.0 && !r.present(n, "push_impulse_Ns")) {
    r.error(StrictYamlReader::get(n, "push_rate_per_s"), "noise.push_rate_per_s",
            "random pushes need their magnitude noise.push_impulse_Ns");
  }
}

void read_disturbances(StrictYamlReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node list = StrictYamlReader::get(root, "disturbances");
  if (!list.IsDefined() || !r.check_list(list, "disturbances")) return;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string dp = item_path("disturbances", i);
    ScriptedPush d;
    if (!read_fields(r, list[i], dp, disturbance_fields(), d)) continue;
    long long robot = 1;
    if (r.integer(list[i], dp, "robot", robot, 1, 1000000)) {
      if (static_cast<std::size_t>(robot) > s.robots.size()) {
        r.error(StrictYamlReader::get(list[i], "robot"), child_path(dp, "robot"),
                "there is no robot " + std::to_string(robot) + " (the scenario has " + std::to_string(s.robots.size()) +
                    ")");
      }
      d.robot = static_cast<std::size_t>(robot - 1);
    }
    if (std::hypot(d.impulse_x_Ns, d.impulse_y_Ns) > 10.0) {
      r.error(StrictYamlReader::get(list[i], "impulse_Ns"), child_path(dp, "impulse_Ns"),
              "the impulse must be at most 10 N s, got " +
                  common::yaml_float_text(std::hypot(d.impulse_x_Ns, d.impulse_y_Ns)));
    }
    if (d.t_s > s.timing.duration_s + 1e-9) {
      s.load_warnings.push_back(format_warning(
          r.loc(list[i]), dp,
          "t_s " + common::yaml_float_text(d.t_s) + " s lies after the end of the run; the push never happens"));
    }
    s.disturbances.push_back(d);
  }
}

void read_segments(StrictYamlReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node list = StrictYamlReader::get(root, "segments");
  if (!list.IsDefined() || !r.check_list(list, "segments")) return;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = item_path("segments", i);
    WallSegment w;
    if (!read_fields(r, list[i], path, segment_fields(), w)) continue;
    if (!(std::hypot(w.x1_m - w.x0_m, w.y1_m - w.y0_m) >= 1e-6)) {
      r.error(StrictYamlReader::get(list[i], "to_m"), child_path(path, "to_m"),
              "the segment has no length: from_m and to_m are the same point");
      continue;
    }
    s.segments.push_back(w);
  }
}

void read_ground(StrictYamlReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node n = StrictYamlReader::get(root, "ground");
  if (!n.IsDefined()) return;
  if (!read_fields(r, n, "ground", ground_fields(), s.ground)) return;
  const YAML::Node list = StrictYamlReader::get(n, "patches");
  if (!list.IsDefined() || !r.check_list(list, "ground.patches")) return;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string pp = item_path("ground.patches", i);
    FrictionPatch patch;
    if (read_fields(r, list[i], pp, patch_fields(), patch)) {
      if (patch.x_min_m >= patch.x_max_m || patch.y_min_m >= patch.y_max_m) {
        r.error(list[i], pp, "needs x_min_m < x_max_m and y_min_m < y_max_m");
      }
    }
    s.ground.patches.push_back(patch);
  }
}

void read_arena(StrictYamlReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node n = StrictYamlReader::get(root, "arena");
  if (!n.IsDefined()) return;
  Arena& a = s.arena;
  if (!read_fields(r, n, "arena", arena_fields(), a)) return;
  if (a.x_min_m >= a.x_max_m) r.error(n, "arena", "needs x_min_m < x_max_m");
  if (a.y_min_m >= a.y_max_m) r.error(n, "arena", "needs y_min_m < y_max_m");
}

void read_snapshots(StrictYamlReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node n = StrictYamlReader::get(root, "snapshots");
  if (!n.IsDefined()) return;
  const std::string path = "snapshots";
  SnapshotSettings& sn = s.snapshots;
  if (!read_fields(r, n, path, snapshot_fields(), sn)) return;
  if (auto t = StrictYamlReader::get(n, "times_s"); t.IsDefined() && r.check_list(t, "snapshots.times_s")) {
    for (std::size_t i = 0; i < t.size(); ++i) {
      const std::string tp = item_path("snapshots.times_s", i);
      if (auto v = r.parse_double(t[i], tp)) {
        if (*v < 0) {
          r.error(t[i], tp, "time " + common::yaml_float_text(*v) + " s is negative");
        } else if (*v > s.timing.duration_s + 1e-9) {
          // Not an error: a shorter run (e.g. --set timing.duration_s=...) just has fewer pictures.
          s.load_warnings.push_back(format_warning(r.loc(t[i]), tp,
                                                   common::yaml_float_text(*v) + " s lies after the end of the run (" +
                                                       common::yaml_float_text(s.timing.duration_s) +
                                                       " s); no snapshot is taken then"));
        } else {
          sn.times_s.push_back(*v);
        }
      }
    }
    std::sort(sn.times_s.begin(), sn.times_s.end());
  }
  // What the renderer can draw (common/image_limits.hpp).
  if (static_cast<long long>(sn.width_px) * sn.height_px > common::kMaxImagePixels) {
    r.error(n, path,
            "a " + std::to_string(sn.width_px) + "x" + std::to_string(sn.height_px) + " px snapshot is more than " +
                std::to_string(common::kMaxImagePixels / 1'000'000) + " million px");
  }
}

// A section that is a plain map of fields.
template <class T>
void read_plain_section(StrictYamlReader& r, const YAML::Node& root, const char* key, const FieldTable<T>& table,
                        T& out) {
  const YAML::Node n = StrictYamlReader::get(root, key);
  if (n.IsDefined()) read_fields(r, n, key, table, out);
}

}  // namespace

// A scenario that writes none of the hybrid controller's tuning keys gets controller.tuning: auto,
// and then (unless written) kinematic.limit_speed: the continuous point model moves at the speed
// limits the auto-tuned gains assume (docs/controller.md, "Defaults").
void apply_tuning_default(StrictYamlReader& r, const YAML::Node& root, Scenario& s) {
  ControllerSettings& c = s.controller;
  if (c.type != controller::ControllerType::Hybrid) return;
  const YAML::Node n = StrictYamlReader::get(root, "controller");
  for (const char* key : kTuningKeys) {
    if (n.IsDefined() && r.present(n, key)) return;
  }
  c.tuning = Tuning::Auto;
  c.tuning_defaulted = true;
  const YAML::Node k = StrictYamlReader::get(root, "kinematic");
  if (!(k.IsDefined() && r.present(k, "limit_speed"))) s.kinematic.limit_speed = true;
}

void read_scenario_sections(StrictYamlReader& r, const YAML::Node& root, Scenario& s) {
  // name, description (the top-level keys and the required ones are checked by the loader).
  for (const auto& f : top_level_fields()) {
    if (f.type != FieldType::Custom) read_field(r, root, "", f, s);
  }
  r.unsigned64(root, "", "seed", s.seed);
  read_arena(r, root, s);
  read_robots(r, root, s);
  // Sections that depend on the robot count are read only once the robots are known.
  if (!s.robots.empty()) {
    const std::size_t errors_before_targets = r.error_count();
    read_patrol(r, root, s);
    read_formation(r, root, s);
    read_controller(r, root, s, r.error_count() == errors_before_targets);
  }
  read_obstacles(r, root, s);
  check_obstacle_delta_names(r, s);
  read_timing(r, root, s);
  read_plain_section(r, root, "kinematic", kinematic_fields(), s.kinematic);
  read_noise(r, root, s);
  read_plain_section(r, root, "estimation", estimation_fields(), s.estimation);
  read_disturbances(r, root, s);
  read_segments(r, root, s);
  read_ground(r, root, s);
  read_snapshots(r, root, s);
  read_plain_section(r, root, "metrics", metrics_fields(), s.metrics);
  apply_tuning_default(r, root, s);
}

// ---------- step counts ----------

// Largest number of integration steps (kinematic) or physics steps a run may take, like the
// cap of 1e8 control ticks: a tiny step must be refused before a run that would never end.
constexpr double kMaxRunSteps = 1e8;

void check_step_counts(StrictYamlReader& r, const Scenario& s) {
  const double T = s.timing.duration_s;
  const auto check = [&](const std::string& step_key, double step_s, const std::string& what) {
    if (!(T / step_s <= kMaxRunSteps)) {
      const std::string key = r.knows(step_key) ? step_key : "timing.duration_s";
      r.error(r.location(key), key,
              what + " " + common::yaml_float_text(step_s) +
                  " s gives duration_s / step = " + common::yaml_float_text(T / step_s) +
                  " steps; a run takes at most 1e8 (a larger step or a shorter run)");
    }
  };
  using I = KinematicSettings::Integrator;
  if (s.kinematic.integrator == I::Adaptive) check("kinematic.max_step_s", s.kinematic.max_step_s, "max_step_s");
  if (s.kinematic.integrator == I::FixedStep) check("kinematic.fixed_step_s", s.kinematic.fixed_step_s, "fixed_step_s");
  if (s.kinematic.integrator == I::Robotarium) {
    // rps steps unicycles at its TIME_STEP; anything else would not be its step.
    if (s.kinematic.model != KinematicSettings::Model::Unicycle) {
      const std::string key = r.knows("kinematic.model") ? "kinematic.model" : "kinematic.integrator";
      r.error(r.location(key), key,
              "kinematic.integrator: robotarium steps unicycles as the Robotarium simulator does; set kinematic.model: "
              "unicycle");
    }
    if (s.timing.control_period_s != 0.033) {
      const std::string key = r.knows("timing.control_period_s") ? "timing.control_period_s" : "kinematic.integrator";
      r.error(r.location(key), key,
              "kinematic.integrator: robotarium steps at the Robotarium's TIME_STEP 0.033 s, but control_period_s is " +
                  common::yaml_float_text(s.timing.control_period_s) +
                  " s (use kinematic.integrator: sampled for other periods)");
    }
  }
  const double physics_dt = s.timing.control_period_s / s.timing.physics_substeps;
  if (!(T / physics_dt <= kMaxRunSteps)) {
    const std::string key = r.knows("timing.physics_substeps") ? "timing.physics_substeps"
                            : r.knows("timing.physics_dt_s")   ? "timing.physics_dt_s"
                                                               : "timing.duration_s";
    r.error(r.location(key), key,
            "the physics step " + common::yaml_float_text(physics_dt) + " s gives " +
                common::yaml_float_text(T / physics_dt) + " physics steps; a run takes at most 1e8");
  }
}

void check_controller_combinations(StrictYamlReader& r, const Scenario& s) {
  const ControllerSettings& c = s.controller;
  const char* key = "controller.unicycle_map";
  const bool robotarium_pipeline = c.type == controller::ControllerType::BarrierCertificate &&
                                   c.barrier_certificate.pipeline != controller::BarrierPipeline::Hybridnav;
  if (c.baseline.mapping == controller::UnicycleMapping::SiToUni && !robotarium_pipeline &&
      c.type != controller::ControllerType::Hybrid) {
    const std::string filter = c.type == controller::ControllerType::Orca
                                   ? std::string("ORCA acts")
                                   : std::string("the barrier certificates' `hybridnav` pipeline acts");
    r.error(r.location(key), key,
            "si_to_uni maps a velocity of the robot's axle midpoint, but " + filter +
                " on the points P (lookahead_m ahead of it), so P would not move as the safety filter says "
                "(on swap8 pairs came 0.12 m apart under a 0.15 m barrier); use unicycle_map: "
                "feedback_linearization, or controller.barrier_certificate.pipeline: robotarium (the barrier and "
                "si_to_uni both at the axle midpoint, as the Robotarium)");
  }
}

// ---------- physical checks ----------

std::string robot_label(const Scenario& s, std::size_t i) {
  std::string label = "robot " + std::to_string(i + 1);
  if (!s.robots[i].name.empty()) label += " ('" + s.robots[i].name + "')";
  return label;
}

// A position in messages, to 6 significant digits (an axle at 0.19999999999999998 reads 0.2).
std::string point_text(double x, double y) {
  return "(" + common::significant_text(x, 6) + ", " + common::significant_text(y, 6) + ")";
}

// The physical range checks the physics world makes (robots/physics_world.cpp, validate_config;
// robots/diff_drive_robot.cpp, validate_body_params), made here so that each error names the
// file:line:col and the key path it comes from. Run on a scenario that read without errors.
void check_physical_setup(StrictYamlReader& r, const Scenario& s) {
  // The first of the key paths that was written, else the last one.
  const auto first_known = [&](std::initializer_list<std::string> paths) {
    for (const auto& p : paths) {
      if (r.knows(p)) return p;
    }
    return *(paths.end() - 1);
  };
  std::set<std::string> reported;  // a robot_defaults error is reported once, not per robot
  const auto report = [&](const std::string& path, const std::string& message) {
    if (!reported.insert(path + "\n" + message).second) return;
    r.error(r.location(path), path, message);
  };

  // Each robot's body: the caster and the centre of mass (static stability on two wheels and a caster).
  for (std::size_t i = 0; i < s.robots.size() && !r.full(); ++i) {
    const RobotBodySettings& b = s.robots[i].body;
    const std::string rp = item_path("robots", i);
    const auto body_key = [&](const char* key) {
      const std::string k = std::string("body.") + key;
      return first_known({rp + "." + k, "robot_defaults." + k, rp});
    };
    // A robot_defaults value is reported once, for every robot that takes it.
    const auto who_for = [&](const std::string& key) {
      return key.starts_with("robot_defaults") ? std::string("the robots' body") : robot_label(s, i);
    };
    const std::string caster_key = body_key("caster_offset_m");
    if (b.caster_offset_m == 0.0) {
      report(caster_key, who_for(caster_key) + ": the caster must be off the wheel axle (caster_offset_m = 0)");
    } else if (std::abs(b.caster_offset_m) + b.caster_radius_m > b.chassis_radius_m) {
      report(caster_key,
             who_for(caster_key) +
                 ": the caster sphere must lie within the chassis footprint: |caster_offset_m| + caster_radius_m = " +
                 common::yaml_float_text(std::abs(b.caster_offset_m) + b.caster_radius_m) +
                 " m is more than chassis_radius_m = " + common::yaml_float_text(b.chassis_radius_m) + " m");
    } else {
      const bool same_side = b.chassis_com_x_m == 0.0 || ((b.chassis_com_x_m > 0.0) == (b.caster_offset_m > 0.0));
      if (!same_side || std::abs(b.chassis_com_x_m) >= std::abs(b.caster_offset_m)) {
        const std::string com_key = body_key("chassis_com_x_m");
        report(com_key, who_for(com_key) +
                            ": the centre of mass (chassis_com_x_m = " + common::yaml_float_text(b.chassis_com_x_m) +
                            " m) must lie between the wheel axle and the caster (caster_offset_m = " +
                            common::yaml_float_text(b.caster_offset_m) + " m)");
      }
    }
  }

  // Ground patches: no two overlapping (each friction is in its field range).
  for (std::size_t i = 0; i < s.ground.patches.size() && !r.full(); ++i) {
    const FrictionPatch& p = s.ground.patches[i];
    const std::string pp = item_path("ground.patches", i);
    for (std::size_t j = 0; j < i; ++j) {
      const FrictionPatch& q = s.ground.patches[j];
      if (p.x_min_m < q.x_max_m && q.x_min_m < p.x_max_m && p.y_min_m < q.y_max_m && q.y_min_m < p.y_max_m) {
        report(pp,
               "overlaps ground.patches[" + std::to_string(j + 1) + "] (the wheel friction there would be ambiguous)");
      }
    }
  }

  // Robot placement: the chassis circle around the wheel axle (P minus the look-ahead L along the
  // heading) inside the arena, clear of the obstacle bodies and of the other robots.
  const Arena& a = s.arena;
  std::vector<Pose2> axle(s.robots.size());
  std::vector<bool> placed(s.robots.size(), false);
  for (std::size_t i = 0; i < s.robots.size() && !r.full(); ++i) {
    const ScenarioRobot& rb = s.robots[i];
    const std::string rp = item_path("robots", i);
    const std::string who = robot_label(s, i);
    const double L = rb.lookahead_m;
    const double R = rb.body.chassis_radius_m;
    axle[i] = Pose2{rb.initial.x_m - L * std::cos(rb.initial.theta_rad),
                    rb.initial.y_m - L * std::sin(rb.initial.theta_rad), rb.initial.theta_rad};
    const std::string where = "its chassis (radius " + common::yaml_float_text(R) + " m) around the wheel axle at " +
                              point_text(axle[i].x_m, axle[i].y_m) + " (P at " +
                              point_text(rb.initial.x_m, rb.initial.y_m) + " minus the look-ahead " +
                              common::yaml_float_text(L) + " m along the heading)";
    if (!std::isfinite(axle[i].x_m) || !std::isfinite(axle[i].y_m)) {
      report(first_known({rp + ".x_m", rp}), who + ": the wheel axle position " + point_text(axle[i].x_m, axle[i].y_m) +
                                                 " is not finite (P at " + point_text(rb.initial.x_m, rb.initial.y_m) +
                                                 ", look-ahead " + common::yaml_float_text(L) + " m)");
      continue;
    }
    if (!(axle[i].x_m - R >= a.x_min_m && axle[i].x_m + R <= a.x_max_m && axle[i].y_m - R >= a.y_min_m &&
          axle[i].y_m + R <= a.y_max_m)) {
      const bool x_out = !(axle[i].x_m - R >= a.x_min_m && axle[i].x_m + R <= a.x_max_m);
      report(first_known({rp + (x_out ? ".x_m" : ".y_m"), rp}),
             who + ": " + where + " is not inside the arena [" + common::yaml_float_text(a.x_min_m) + ", " +
                 common::yaml_float_text(a.x_max_m) + "] x [" + common::yaml_float_text(a.y_min_m) + ", " +
                 common::yaml_float_text(a.y_max_m) + "]");
      continue;
    }
    placed[i] = true;
    for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
      const double d = circle_obstacle_distance(axle[i].x_m, axle[i].y_m, R, s.obstacles[k].geometry);
      if (d < 0.0) {
        report(rp, who + ": " + where + " overlaps the body of obstacle '" + s.obstacles[k].name + "' (obstacles[" +
                       std::to_string(k + 1) + "]) by " + common::yaml_float_text(-d) + " m");
      }
    }
  }
  // Pairs: a sweep over x keeps this near-linear for spread-out robots (1000 robots in well under a second).
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    if (placed[i]) order.push_back(i);
  }
  std::sort(order.begin(), order.end(), [&](std::size_t u, std::size_t v) {
    return axle[u].x_m < axle[v].x_m || (axle[u].x_m == axle[v].x_m && u < v);
  });
  double max_r = 0.0;
  for (std::size_t i : order) max_r = std::max(max_r, s.robots[i].body.chassis_radius_m);
  std::vector<std::pair<std::size_t, std::size_t>> overlaps;
  for (std::size_t u = 0; u < order.size(); ++u) {
    const std::size_t i = order[u];
    for (std::size_t v = u + 1; v < order.size() && axle[order[v]].x_m - axle[i].x_m <= 2.0 * max_r; ++v) {
      const std::size_t j = order[v];
      const double d = circle_circle_distance(axle[i].x_m, axle[i].y_m, s.robots[i].body.chassis_radius_m, axle[j].x_m,
                                              axle[j].y_m, s.robots[j].body.chassis_radius_m);
      if (d < 0.0) overlaps.emplace_back(std::min(i, j), std::max(i, j));
    }
    if (overlaps.size() > 200) break;
  }
  std::sort(overlaps.begin(), overlaps.end(), [](const auto& p, const auto& q) {
    return p.second < q.second || (p.second == q.second && p.first < q.first);
  });
  for (const auto& [i, j] : overlaps) {
    if (r.full()) break;
    const double d = circle_circle_distance(axle[i].x_m, axle[i].y_m, s.robots[i].body.chassis_radius_m, axle[j].x_m,
                                            axle[j].y_m, s.robots[j].body.chassis_radius_m);
    report(item_path("robots", j),
           robot_label(s, i) + " and " + robot_label(s, j) + ": their chassis around the wheel axles at " +
               point_text(axle[i].x_m, axle[i].y_m) + " and " + point_text(axle[j].x_m, axle[j].y_m) + " overlap by " +
               common::yaml_float_text(-d) + " m");
  }
}

}  // namespace hybridnav::worlds
