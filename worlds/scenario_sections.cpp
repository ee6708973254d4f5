#include "worlds/scenario_sections.hpp"

#include "worlds/obstacle_distance.hpp"
#include "worlds/scenario_loader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <set>

namespace hybridnav::worlds {

using controller::Polynomial;
using controller::Rational;
using controller::VariableSet;

namespace {


void read_parameter(StrictYamlReader& r, const YAML::Node& n, const std::string& path, ParameterSpec& out,
                    bool positive) {
  if (!r.check_map(n, path, Keys{"min", "max", "initial", "weight", "target"})) return;
  const NumberRule rule{positive ? NumberRule::Kind::Positive : NumberRule::Kind::Any};
  r.number(n, path, "min", out.min, rule);
  r.number(n, path, "max", out.max, rule);
  r.number(n, path, "initial", out.initial, rule);
  r.number(n, path, "weight", out.weight, {NumberRule::Kind::NonNegative});
  r.number(n, path, "target", out.target);
  if (out.min > out.max) {
    r.error(n, path, "min " + shortest(out.min) + " is larger than max " + shortest(out.max));
  } else if (out.initial < out.min || out.initial > out.max) {
    r.error(n, path, "initial " + shortest(out.initial) + " lies outside [min, max] = [" +
                         shortest(out.min) + ", " + shortest(out.max) + "]");
  }
}

void read_body(StrictYamlReader& r, const YAML::Node& n, const std::string& path, RobotBodyParams& b) {
  if (!r.check_map(n, path, Keys{"chassis_radius_m", "chassis_height_m", "chassis_clearance_m",
                                 "chassis_mass_kg", "wheel_radius_m", "wheel_mass_kg", "axle_length_m",
                                 "caster_radius_m", "caster_offset_m", "wheel_speed_max_radps",
                                 "wheel_torque_max_Nm", "v_max_mps", "omega_max_radps", "chassis_com_x_m",
                                 "chassis_friction"})) {
    return;
  }
  const NumberRule pos{NumberRule::Kind::Positive};
  r.number(n, path, "chassis_radius_m", b.chassis_radius_m, pos);
  r.number(n, path, "chassis_height_m", b.chassis_height_m, pos);
  r.number(n, path, "chassis_clearance_m", b.chassis_clearance_m, {NumberRule::Kind::NonNegative});
  r.number(n, path, "chassis_mass_kg", b.chassis_mass_kg, pos);
  r.number(n, path, "wheel_radius_m", b.wheel_radius_m, pos);
  r.number(n, path, "wheel_mass_kg", b.wheel_mass_kg, pos);
  r.number(n, path, "axle_length_m", b.axle_length_m, pos);
  r.number(n, path, "caster_radius_m", b.caster_radius_m, pos);
  r.number(n, path, "caster_offset_m", b.caster_offset_m);
  r.number(n, path, "wheel_speed_max_radps", b.wheel_speed_max_radps, pos);
  r.number(n, path, "wheel_torque_max_Nm", b.wheel_torque_max_Nm, pos);
  r.number(n, path, "v_max_mps", b.v_max_mps, pos);
  r.number(n, path, "omega_max_radps", b.omega_max_radps, pos);
  r.number(n, path, "chassis_com_x_m", b.chassis_com_x_m);
  r.number(n, path, "chassis_friction", b.chassis_friction, {NumberRule::Kind::NonNegative});
}

struct RobotDefaults {
  double collision_radius_m{0.15};
  double lookahead_m{0.1};
  RobotBodyParams body;
};

void read_robot_fields(StrictYamlReader& r, const YAML::Node& n, const std::string& path, double& radius,
                       double& lookahead, RobotBodyParams& body) {
  r.number(n, path, "collision_radius_m", radius, {NumberRule::Kind::Positive});
  r.number(n, path, "lookahead_m", lookahead, {NumberRule::Kind::Positive});
  const YAML::Node b = StrictYamlReader::get(n, "body");
  if (b.IsDefined()) read_body(r, b, child_path(path, "body"), body);
}

void read_robots(StrictYamlReader& r, const YAML::Node& root, Scenario& s) {
  RobotDefaults defaults;
  const YAML::Node d = StrictYamlReader::get(root, "robot_defaults");
  if (d.IsDefined() && r.check_map(d, "robot_defaults", Keys{"collision_radius_m", "lookahead_m", "body"})) {
    read_robot_fields(r, d, "robot_defaults", defaults.collision_radius_m, defaults.lookahead_m, defaults.body);
  }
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
    const YAML::Node n = list[i];
    const std::string path = item_path("robots", i);
    RobotSpec robot;
    robot.collision_radius_m = defaults.collision_radius_m;
    robot.lookahead_m = defaults.lookahead_m;
    robot.body = defaults.body;
    if (r.check_map(n, path, Keys{"name", "x_m", "y_m", "theta_rad", "collision_radius_m", "lookahead_m", "body"})) {
      for (const char* k : {"x_m", "y_m", "theta_rad"}) r.require(n, path, k);
      r.string(n, path, "name", robot.name);
      r.number(n, path, "x_m", robot.initial.x_m);
      r.number(n, path, "y_m", robot.initial.y_m);
      r.angle(n, path, "theta_rad", robot.initial.theta_rad);
      read_robot_fields(r, n, path, robot.collision_radius_m, robot.lookahead_m, robot.body);
    }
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
    if (!r.check_map(n, path, Keys{"robots", "polynomials"})) continue;
    r.require(n, path, "robots");
    r.require(n, path, "polynomials");
    PatrolSpec spec;
    const YAML::Node robots = StrictYamlReader::get(n, "robots");
    const std::string rpath = child_path(path, "robots");
    if (robots.IsDefined()) {
      if (robots.IsScalar() && robots.Scalar() == "all") {
        for (std::size_t k = 0; k < s.robots.size(); ++k) spec.robots.push_back(k);
      } else if (r.check_list(robots, rpath)) {
        std::set<std::size_t> seen;
        for (std::size_t k = 0; k < robots.size(); ++k) {
          const YAML::Node rn = robots[k];
          const std::string ipath = item_path(rpath, k);
          long long idx = 0;
          if (!rn.IsScalar() || rn.Tag() == "!") {
            r.error(rn, ipath, "expected a robot number (1 to " + std::to_string(s.robots.size()) +
                                   "), got " + type_name(rn));
            continue;
          }
          const std::string& t = rn.Scalar();
          const auto res = std::from_chars(t.data(), t.data() + t.size(), idx);
          if (t.empty() || res.ec != std::errc() || res.ptr != t.data() + t.size() || idx < 1 ||
              static_cast<std::size_t>(idx) > s.robots.size()) {
            r.error(rn, ipath, "expected a robot number from 1 to " + std::to_string(s.robots.size()) +
                                   ", got '" + t + "'");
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

bool read_pair(StrictYamlReader& r, const YAML::Node& map, const std::string& path, std::string_view key,
               double& a, double& b, NumberRule rule) {
  const YAML::Node n = StrictYamlReader::get(map, key);
  if (!n.IsDefined()) return false;
  const std::string p = child_path(path, key);
  r.remember(p, n);
  if (!n.IsSequence() || n.size() != 2) {
    r.error(n, p, "expected a list of two numbers, got " + type_name(n));
    return false;
  }
  const auto va = r.parse_double(n[0], item_path(p, 0));
  const auto vb = r.parse_double(n[1], item_path(p, 1));
  if (!va || !vb) return false;
  if (!r.check_rule(n[0], item_path(p, 0), *va, rule) || !r.check_rule(n[1], item_path(p, 1), *vb, rule)) {
    return false;
  }
  a = *va;
  b = *vb;
  return true;
}

void read_geometry(StrictYamlReader& r, const YAML::Node& n, const std::string& path, ObstacleGeometry& g) {
  if (!r.check_map(n, path, Keys{"type", "center_m", "size_m", "radius_m", "radii_m", "yaw_rad", "height_m"})) {
    return;
  }
  r.require(n, path, "type");
  using K = ObstacleGeometry::Kind;
  r.choice<K>(n, path, "type", g.kind,
              {{"none", K::None}, {"box", K::Box}, {"disc", K::Disc}, {"ellipse", K::Ellipse}});
  const NumberRule pos{NumberRule::Kind::Positive};
  read_pair(r, n, path, "center_m", g.center_x_m, g.center_y_m, {});
  r.angle(n, path, "yaw_rad", g.yaw_rad);
  r.number(n, path, "height_m", g.height_m, pos);
  const bool has_size = read_pair(r, n, path, "size_m", g.size_x_m, g.size_y_m, pos);
  const bool has_radius = r.number(n, path, "radius_m", g.radius_m, pos);
  const bool has_radii = read_pair(r, n, path, "radii_m", g.radius_x_m, g.radius_y_m, pos);
  auto need = [&](bool has, const char* key, const char* kind) {
    if (!has && !r.present(n, key)) r.error(n, path, std::string("a ") + kind + " needs '" + key + "'");
  };
  auto forbid = [&](const char* key, const char* kind) {
    if (r.present(n, key)) {
      r.error(StrictYamlReader::get(n, key), child_path(path, key), std::string("'") + key + "' does not apply to a " + kind);
    }
  };
  switch (g.kind) {
    case K::Box: need(has_size, "size_m", "box"); forbid("radius_m", "box"); forbid("radii_m", "box"); break;
    case K::Disc: need(has_radius, "radius_m", "disc"); forbid("size_m", "disc"); forbid("radii_m", "disc"); break;
    case K::Ellipse: need(has_radii, "radii_m", "ellipse"); forbid("size_m", "ellipse"); forbid("radius_m", "ellipse"); break;
    case K::None: break;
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
    ObstacleSpec o;
    o.name = "obstacle " + std::to_string(i + 1);
    if (!r.check_map(n, path, Keys{"name", "boundary", "free_side", "geometry"})) continue;
    r.require(n, path, "boundary");
    r.string(n, path, "name", o.name);
    const YAML::Node b = StrictYamlReader::get(n, "boundary");
    if (b.IsDefined()) {
      if (auto p = r.polynomial(b, child_path(path, "boundary"), xy)) {
        o.boundary = *p;
        if (o.boundary.polynomial.is_constant()) {
          r.error(b, child_path(path, "boundary"), "a constant boundary describes no obstacle");
        }
      }
    }
    r.choice<FreeSide>(n, path, "free_side", o.free_side,
                       {{"initial", FreeSide::Initial}, {"positive", FreeSide::Positive},
                        {"negative", FreeSide::Negative}});
    const YAML::Node g = StrictYamlReader::get(n, "geometry");
    if (g.IsDefined()) read_geometry(r, g, child_path(path, "geometry"), o.geometry);
    const auto [it, inserted] = names.emplace(o.name, i);
    if (!inserted) {
      r.error(n, child_path(path, "name"), "name '" + o.name + "' is already used by obstacles[" +
                                               std::to_string(it->second + 1) + "]");
    }
    s.obstacles.push_back(o);
  }
}

std::vector<std::vector<PolynomialText>> read_poly_matrix(StrictYamlReader& r, const YAML::Node& n,
                                                          const std::string& path,
                                                          const VariableSet& vars) {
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
                        WeightMatrixSpec& w) {
  r.remember(path, n);
  using K = WeightMatrixSpec::Kind;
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

void read_controller(StrictYamlReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node n = StrictYamlReader::get(root, "controller");
  if (!n.IsDefined()) return;
  const std::string path = "controller";
  if (!r.check_map(n, path, Keys{"type", "mu", "gamma1", "gamma2", "chi", "chi_mode", "chi_arrival_distance_m", "b_min", "W", "explicit",
                                 "dwell_time_s", "jump_v_tolerance", "velocity_scaling", "speed_fraction",
                                 "task_gain", "unicycle_map", "si_to_uni", "barrier_certificate", "orca", "barrier",
                                 "local_barrier", "tuning"})) {
    return;
  }
  ControllerSpec& c = s.controller;
  r.choice<ControllerType>(n, path, "type", c.type,
                           {{"hybrid", ControllerType::Hybrid},
                            {"barrier_certificate", ControllerType::BarrierCertificate},
                            {"orca", ControllerType::Orca}});
  r.number(n, path, "task_gain", c.baseline.task_gain, {NumberRule::Kind::Positive});
  r.choice<UnicycleMap>(n, path, "unicycle_map", c.baseline.unicycle_map,
                        {{"feedback_linearization", UnicycleMap::FeedbackLinearization},
                         {"si_to_uni", UnicycleMap::SiToUni}});
  if (auto m = StrictYamlReader::get(n, "si_to_uni"); m.IsDefined()) {
    const std::string sp = "controller.si_to_uni";
    if (r.check_map(m, sp, Keys{"gain", "angular_limit_rad_s"})) {
      r.number(m, sp, "gain", c.baseline.si_to_uni_gain, {NumberRule::Kind::Positive});
      r.number(m, sp, "angular_limit_rad_s", c.baseline.si_to_uni_angular_limit_rad_s, {NumberRule::Kind::Positive});
    }
  }
  if (auto b = StrictYamlReader::get(n, "barrier_certificate"); b.IsDefined()) {
    const std::string bp = "controller.barrier_certificate";
    auto& bc = c.barrier_certificate;
    if (r.check_map(b, bp, Keys{"gamma", "safety_radius_m", "max_speed_mps"})) {
      r.number(b, bp, "gamma", bc.gamma, {NumberRule::Kind::Positive});
      r.number(b, bp, "safety_radius_m", bc.safety_radius_m, {NumberRule::Kind::Positive});
      r.number(b, bp, "max_speed_mps", bc.max_speed_mps, {NumberRule::Kind::Positive});
    }
  }
  if (auto o = StrictYamlReader::get(n, "orca"); o.IsDefined()) {
    const std::string op = "controller.orca";
    auto& oc = c.orca;
    if (r.check_map(o, op, Keys{"radius_m", "time_horizon_s", "obstacle_time_horizon_s", "neighbor_distance_m",
                                "max_speed_mps", "keep_right_rad"})) {
      double radius = 0.0;
      if (r.number(o, op, "radius_m", radius, {NumberRule::Kind::Positive})) oc.radius_m = radius;
      r.number(o, op, "time_horizon_s", oc.time_horizon_s, {NumberRule::Kind::Positive});
      r.number(o, op, "obstacle_time_horizon_s", oc.obstacle_time_horizon_s, {NumberRule::Kind::Positive});
      r.number(o, op, "neighbor_distance_m", oc.neighbor_distance_m, {NumberRule::Kind::Positive});
      r.number(o, op, "max_speed_mps", oc.max_speed_mps, {NumberRule::Kind::Positive});
      r.number(o, op, "keep_right_rad", oc.keep_right_rad, {NumberRule::Kind::NonNegative});
    }
  }
  r.number(n, path, "mu", c.mu, {NumberRule::Kind::Fraction01Open});
  r.choice<BarrierKind>(n, path, "barrier", c.barrier, {{"product", BarrierKind::Product}, {"local", BarrierKind::Local}});
  r.choice<Tuning>(n, path, "tuning", c.tuning, {{"manual", Tuning::Manual}, {"auto", Tuning::Auto}});
  if (auto lb = StrictYamlReader::get(n, "local_barrier"); lb.IsDefined()) {
    const std::string lp = "controller.local_barrier";
    if (r.check_map(lb, lp, Keys{"margin_m", "pair_delta_m2", "obstacle_delta"})) {
      double v = 0.0;
      if (r.number(lb, lp, "margin_m", v, {NumberRule::Kind::Positive})) c.local_barrier.margin_m = v;
      if (r.number(lb, lp, "pair_delta_m2", v, {NumberRule::Kind::Positive})) c.local_barrier.pair_delta_m2 = v;
      if (auto od = StrictYamlReader::get(lb, "obstacle_delta"); od.IsDefined()) {
        // Keys are obstacle names, checked against the obstacles once they are read.
        const std::string odp = lp + ".obstacle_delta";
        if (!od.IsMap()) {
          r.error(od, odp, "expected a map from obstacle names to deltas, got " + type_name(od));
        } else {
          std::vector<std::string_view> keys;
          for (auto it = od.begin(); it != od.end(); ++it) {
            if (it->first.IsScalar()) keys.push_back(it->first.Scalar());
          }
          if (r.check_map(od, odp, keys)) {
            for (auto it = od.begin(); it != od.end(); ++it) {
              if (!it->first.IsScalar()) continue;
              const std::string name = it->first.Scalar();
              if (r.number(od, odp, name, v, {NumberRule::Kind::Positive})) c.local_barrier.obstacle_delta[name] = v;
              r.remember(odp + "." + name, it->first);  // a wrong name is reported at the name
            }
          }
        }
      }
    }
  }
  if (auto g = StrictYamlReader::get(n, "gamma1"); g.IsDefined()) read_parameter(r, g, "controller.gamma1", c.gamma1, true);
  if (auto g = StrictYamlReader::get(n, "gamma2"); g.IsDefined()) read_parameter(r, g, "controller.gamma2", c.gamma2, true);
  if (auto chi = StrictYamlReader::get(n, "chi"); chi.IsDefined() && r.check_list(chi, "controller.chi")) {
    for (std::size_t i = 0; i < chi.size(); ++i) {
      ParameterSpec p{-1e3, 1e3, 1.0, 1.0, 1.0};
      read_parameter(r, chi[i], item_path("controller.chi", i), p, false);
      c.chi.push_back(p);
    }
  }
  r.choice<ChiMode>(n, path, "chi_mode", c.chi_mode,
                    {{"constant", ChiMode::Constant},
                     {"unit_speed", ChiMode::UnitSpeed},
                     {"arrive_then_patrol", ChiMode::ArriveThenPatrol}});
  r.number(n, path, "chi_arrival_distance_m", c.chi_arrival_distance_m, {NumberRule::Kind::Positive});
  if (auto b = StrictYamlReader::get(n, "b_min"); b.IsDefined()) {
    r.remember("controller.b_min", b);
    if (b.IsScalar() && (b.Scalar() == "initial" || b.Scalar() == "target")) {
      c.b_min_mode = b.Scalar() == "initial" ? BMinMode::Initial : BMinMode::Target;
    } else if (b.IsScalar() && !r.is_quoted(b)) {
      if (auto v = r.parse_double(b, "controller.b_min")) {
        if (r.check_rule(b, "controller.b_min", *v, {NumberRule::Kind::Positive})) {
          c.b_min_mode = BMinMode::Value;
          c.b_min_value = *v;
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
    const std::string ep = "controller.explicit";
    if (r.check_map(e, ep, Keys{"f_b", "g", "Lambda"})) {
      for (const char* k : {"f_b", "g", "Lambda"}) r.require(e, ep, k);
      const VariableSet vars = VariableSet::agents(s.robots.size());
      ExplicitDesignSpec d;
      const std::size_t n_state = 2 * s.robots.size();
      if (auto fb = StrictYamlReader::get(e, "f_b"); fb.IsDefined() && r.check_list(fb, ep + ".f_b")) {
        if (fb.size() != n_state) {
          r.error(fb, ep + ".f_b", "expected " + std::to_string(n_state) + " entries (2 per robot), got " +
                                       std::to_string(fb.size()));
        }
        for (std::size_t i = 0; i < fb.size(); ++i) {
          auto p = r.polynomial(fb[i], item_path(ep + ".f_b", i), vars);
          d.f_b.push_back(p ? *p : PolynomialText{"0", Polynomial()});
        }
      }
      if (auto g = StrictYamlReader::get(e, "g"); g.IsDefined()) {
        d.g = read_poly_matrix(r, g, ep + ".g", vars);
        if (g.IsSequence() && d.g.size() != n_state) {
          r.error(g, ep + ".g", "expected " + std::to_string(n_state) + " rows (2 per robot), got " +
                                    std::to_string(d.g.size()));
        }
        for (std::size_t i = 1; i < d.g.size(); ++i) {
          if (d.g[i].size() != d.g[0].size()) {
            r.error(g[i], item_path(ep + ".g", i), "has " + std::to_string(d.g[i].size()) +
                                                       " columns, row 1 has " + std::to_string(d.g[0].size()));
          }
        }
      }
      if (auto l = StrictYamlReader::get(e, "Lambda"); l.IsDefined()) {
        const std::size_t s_count = target_polynomial_count(s);
        d.lambda = read_poly_matrix(r, l, ep + ".Lambda", vars);
        if (l.IsSequence()) {
          bool square = d.lambda.size() == s_count;
          for (const auto& row : d.lambda) square = square && row.size() == s_count;
          if (!square) {
            r.error(l, ep + ".Lambda", "expected a " + std::to_string(s_count) + " x " + std::to_string(s_count) +
                                           " matrix (one row and column per target polynomial)");
          }
        }
      }
      c.explicit_design = d;
    }
  }
  r.number(n, path, "dwell_time_s", c.dwell_time_s, {NumberRule::Kind::NonNegative});
  r.number(n, path, "jump_v_tolerance", c.jump_v_tolerance, {NumberRule::Kind::NonNegative});
  r.choice<VelocityScaling>(n, path, "velocity_scaling", c.velocity_scaling,
                            {{"slow_only", VelocityScaling::SlowOnly}, {"to_limit", VelocityScaling::ToLimit}});
  r.number(n, path, "speed_fraction", c.speed_fraction, {NumberRule::Kind::Positive});
  if (c.speed_fraction > 1.0) {
    r.error(StrictYamlReader::get(n, "speed_fraction"), "controller.speed_fraction",
            "must be at most 1 (a fraction of the limits), got " + shortest(c.speed_fraction));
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
  if (!r.check_map(n, path, Keys{"duration_s", "control_period_s", "physics_profile", "physics_substeps",
                                 "physics_dt_s", "solver_iterations", "output_period_s"})) {
    return;
  }
  TimingSpec& t = s.timing;
  if (r.choice<PhysicsProfile>(n, path, "physics_profile", t.physics_profile,
                               {{"reference", PhysicsProfile::Reference}, {"fast", PhysicsProfile::Fast}})) {
    const bool reference = t.physics_profile == PhysicsProfile::Reference;
    t.physics_substeps = reference ? kReferenceSubsteps : kFastSubsteps;
    t.solver_iterations = reference ? kReferenceSolverIterations : kFastSolverIterations;
  }
  const NumberRule pos{NumberRule::Kind::Positive};
  r.number(n, path, "duration_s", t.duration_s, pos);
  r.number(n, path, "control_period_s", t.control_period_s, pos);
  const bool has_output = r.number(n, path, "output_period_s", t.output_period_s, pos);
  if (!has_output) t.output_period_s = t.control_period_s;
  r.integer(n, path, "physics_substeps", t.physics_substeps, 1, 100000);
  r.integer(n, path, "solver_iterations", t.solver_iterations, 1, 10000);
  double dt = 0.0;
  if (r.number(n, path, "physics_dt_s", dt, pos)) {
    if (r.present(n, "physics_substeps")) {
      r.error(StrictYamlReader::get(n, "physics_dt_s"), "timing.physics_dt_s",
              "give either physics_dt_s or physics_substeps, not both");
    } else {
      const double ratio = t.control_period_s / dt;
      const double whole = std::round(ratio);
      if (whole < 1 || std::abs(ratio - whole) > 1e-9 * ratio) {
        r.error(StrictYamlReader::get(n, "physics_dt_s"), "timing.physics_dt_s",
                shortest(dt) + " s does not divide control_period_s " + shortest(t.control_period_s) +
                    " s a whole number of times (ratio " + shortest(ratio) + ")");
      } else {
        t.physics_substeps = static_cast<int>(whole);
      }
    }
  }
  if (t.control_period_s > t.duration_s) {
    r.error(n, path, "control_period_s " + shortest(t.control_period_s) + " is longer than duration_s " +
                         shortest(t.duration_s));
  }
  if (t.duration_s / t.control_period_s > 1e8) {
    r.error(n, path, "duration_s / control_period_s exceeds 1e8 ticks");
  }
}

void read_kinematic(StrictYamlReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node n = StrictYamlReader::get(root, "kinematic");
  if (!n.IsDefined()) return;
  const std::string path = "kinematic";
  if (!r.check_map(n, path, Keys{"model", "integrator", "rel_tol", "abs_tol", "max_step_s", "fixed_step_s"})) {
    return;
  }
  KinematicSpec& k = s.kinematic;
  r.choice<KinematicSpec::Model>(n, path, "model", k.model,
                                 {{"point", KinematicSpec::Model::Point}, {"unicycle", KinematicSpec::Model::Unicycle}});
  r.choice<KinematicSpec::Integrator>(
      n, path, "integrator", k.integrator,
      {{"adaptive", KinematicSpec::Integrator::Adaptive}, {"fixed_step", KinematicSpec::Integrator::FixedStep},
       {"sampled", KinematicSpec::Integrator::Sampled}});
  const NumberRule pos{NumberRule::Kind::Positive};
  r.number(n, path, "rel_tol", k.rel_tol, pos);
  r.number(n, path, "abs_tol", k.abs_tol, pos);
  r.number(n, path, "max_step_s", k.max_step_s, pos);
  r.number(n, path, "fixed_step_s", k.fixed_step_s, pos);
}

void read_noise(StrictYamlReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node n = StrictYamlReader::get(root, "noise");
  if (!n.IsDefined()) return;
  const std::string path = "noise";
  if (!r.check_map(n, path, Keys{"pose_sigma_m", "heading_sigma_rad", "delay_ticks", "wheel_gain_sigma",
                                 "wheel_bias_sigma_radps", "wheel_radius_sigma", "axle_length_sigma",
                                 "push_rate_per_s", "push_impulse_Ns"})) {
    return;
  }
  const NumberRule nn{NumberRule::Kind::NonNegative};
  r.number(n, path, "pose_sigma_m", s.noise.pose_sigma_m, nn);
  r.number(n, path, "heading_sigma_rad", s.noise.heading_sigma_rad, nn);
  r.integer(n, path, "delay_ticks", s.noise.delay_ticks, 0, 1000);
  r.number(n, path, "wheel_gain_sigma", s.noise.wheel_gain_sigma, nn);
  r.number(n, path, "wheel_bias_sigma_radps", s.noise.wheel_bias_sigma_radps, nn);
  for (const char* key : {"wheel_radius_sigma", "axle_length_sigma"}) {
    double& out = std::string_view(key) == "wheel_radius_sigma" ? s.noise.wheel_radius_sigma : s.noise.axle_length_sigma;
    if (r.number(n, path, key, out, nn) && out > 0.1) {
      r.error(StrictYamlReader::get(n, key), child_path(path, key),
              "must be at most 0.1 (a fraction of the nominal value), got " + shortest(out));
    }
  }
  if (r.number(n, path, "push_rate_per_s", s.noise.push_rate_per_s, nn) && s.noise.push_rate_per_s > 100.0) {
    r.error(StrictYamlReader::get(n, "push_rate_per_s"), "noise.push_rate_per_s",
            "must be at most 100 pushes per second, got " + shortest(s.noise.push_rate_per_s));
  }
  if (r.number(n, path, "push_impulse_Ns", s.noise.push_impulse_Ns, nn) && s.noise.push_impulse_Ns > 10.0) {
    r.error(StrictYamlReader::get(n, "push_impulse_Ns"), "noise.push_impulse_Ns",
            "must be at most 10 N s, got " + shortest(s.noise.push_impulse_Ns));
  }
  if (s.noise.push_rate_per_s > 0.0 && !r.present(n, "push_impulse_Ns")) {
    r.error(StrictYamlReader::get(n, "push_rate_per_s"), "noise.push_rate_per_s",
            "random pushes need their magnitude noise.push_impulse_Ns");
  }
}

void read_disturbances(StrictYamlReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node list = StrictYamlReader::get(root, "disturbances");
  if (!list.IsDefined() || !r.check_list(list, "disturbances")) return;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string dp = item_path("disturbances", i);
    if (!r.check_map(list[i], dp, Keys{"t_s", "robot", "impulse_Ns"})) continue;
    for (const char* k : {"t_s", "robot", "impulse_Ns"}) r.require(list[i], dp, k);
    DisturbanceSpec d;
    r.number(list[i], dp, "t_s", d.t_s, {NumberRule::Kind::NonNegative});
    long long robot = 1;
    if (r.integer(list[i], dp, "robot", robot, 1, 1000000)) {
      if (static_cast<std::size_t>(robot) > s.robots.size()) {
        r.error(StrictYamlReader::get(list[i], "robot"), child_path(dp, "robot"),
                "there is no robot " + std::to_string(robot) + " (the scenario has " +
                    std::to_string(s.robots.size()) + ")");
      }
      d.robot = static_cast<std::size_t>(robot - 1);
    }
    if (r.present(list[i], "impulse_Ns")) {
      read_pair(r, list[i], dp, "impulse_Ns", d.impulse_x_Ns, d.impulse_y_Ns, {});
      if (std::hypot(d.impulse_x_Ns, d.impulse_y_Ns) > 10.0) {
        r.error(StrictYamlReader::get(list[i], "impulse_Ns"), child_path(dp, "impulse_Ns"),
                "the impulse must be at most 10 N s, got " + shortest(std::hypot(d.impulse_x_Ns, d.impulse_y_Ns)));
      }
    }
    if (d.t_s > s.timing.duration_s + 1e-9) {
      const SourceLocation at = r.loc(list[i]);
      s.load_warnings.push_back(at.file + ":" + std::to_string(at.line) + ":" + std::to_string(at.column) +
                                ": warning: " + dp + ": t_s " + shortest(d.t_s) +
                                " s lies after the end of the run; the push never happens");
    }
    s.disturbances.push_back(d);
  }
}

void read_ground(StrictYamlReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node n = StrictYamlReader::get(root, "ground");
  if (!n.IsDefined()) return;
  const std::string path = "ground";
  if (!r.check_map(n, path, Keys{"wheel_friction", "contact_model", "slip_stiffness_N_per_mps", "patches"})) return;
  const NumberRule nn{NumberRule::Kind::NonNegative};
  r.number(n, path, "wheel_friction", s.ground.wheel_friction, nn);
  if (s.ground.wheel_friction > 10.0) {
    r.error(StrictYamlReader::get(n, "wheel_friction"), "ground.wheel_friction",
            "must be at most 10 (Bullet's friction cap), got " + shortest(s.ground.wheel_friction));
  }
  r.choice<WheelContactModel>(n, path, "contact_model", s.ground.contact_model,
                              {{"creep", WheelContactModel::Creep}, {"coulomb", WheelContactModel::Coulomb}});
  if (r.number(n, path, "slip_stiffness_N_per_mps", s.ground.slip_stiffness_N_per_mps, {NumberRule::Kind::Positive}) &&
      s.ground.slip_stiffness_N_per_mps > 1e4) {
    r.error(StrictYamlReader::get(n, "slip_stiffness_N_per_mps"), "ground.slip_stiffness_N_per_mps",
            "must be at most 1e4 N per m/s, got " + shortest(s.ground.slip_stiffness_N_per_mps));
  }
  const YAML::Node list = StrictYamlReader::get(n, "patches");
  if (!list.IsDefined() || !r.check_list(list, "ground.patches")) return;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string pp = item_path("ground.patches", i);
    FrictionPatch patch;
    if (r.check_map(list[i], pp, Keys{"x_min_m", "x_max_m", "y_min_m", "y_max_m", "wheel_friction"})) {
      for (const char* k : {"x_min_m", "x_max_m", "y_min_m", "y_max_m", "wheel_friction"}) r.require(list[i], pp, k);
      r.number(list[i], pp, "x_min_m", patch.x_min_m);
      r.number(list[i], pp, "x_max_m", patch.x_max_m);
      r.number(list[i], pp, "y_min_m", patch.y_min_m);
      r.number(list[i], pp, "y_max_m", patch.y_max_m);
      r.number(list[i], pp, "wheel_friction", patch.wheel_friction, nn);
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
  const std::string path = "arena";
  if (!r.check_map(n, path, Keys{"x_min_m", "x_max_m", "y_min_m", "y_max_m", "walls", "wall_height_m",
                                 "wall_thickness_m"})) {
    return;
  }
  Arena& a = s.arena;
  r.number(n, path, "x_min_m", a.x_min_m);
  r.number(n, path, "x_max_m", a.x_max_m);
  r.number(n, path, "y_min_m", a.y_min_m);
  r.number(n, path, "y_max_m", a.y_max_m);
  r.boolean(n, path, "walls", a.walls);
  r.number(n, path, "wall_height_m", a.wall_height_m, {NumberRule::Kind::Positive});
  r.number(n, path, "wall_thickness_m", a.wall_thickness_m, {NumberRule::Kind::Positive});
  if (a.x_min_m >= a.x_max_m) r.error(n, path, "needs x_min_m < x_max_m");
  if (a.y_min_m >= a.y_max_m) r.error(n, path, "needs y_min_m < y_max_m");
}

void read_snapshots(StrictYamlReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node n = StrictYamlReader::get(root, "snapshots");
  if (!n.IsDefined()) return;
  const std::string path = "snapshots";
  if (!r.check_map(n, path, Keys{"times_s", "width_px", "height_px", "trail_s", "plots"})) return;
  SnapshotSpec& sn = s.snapshots;
  if (auto t = StrictYamlReader::get(n, "times_s"); t.IsDefined() && r.check_list(t, "snapshots.times_s")) {
    for (std::size_t i = 0; i < t.size(); ++i) {
      const std::string tp = item_path("snapshots.times_s", i);
      if (auto v = r.parse_double(t[i], tp)) {
        if (*v < 0) {
          r.error(t[i], tp, "time " + shortest(*v) + " s is negative");
        } else if (*v > s.timing.duration_s + 1e-9) {
          // Not an error: a shorter run (e.g. --set timing.duration_s=...) just has fewer pictures.
          const SourceLocation at = r.loc(t[i]);
          s.load_warnings.push_back(at.file + ":" + std::to_string(at.line) + ":" + std::to_string(at.column) +
                                    ": warning: " + tp + ": " + shortest(*v) + " s lies after the end of the run (" +
                                    shortest(s.timing.duration_s) + " s); no snapshot is taken then");
        } else {
          sn.times_s.push_back(*v);
        }
      }
    }
    std::sort(sn.times_s.begin(), sn.times_s.end());
  }
  // What the renderer can draw (cli/render_command.cpp): sides of 33 px and more, 40 million px at most.
  r.integer(n, path, "width_px", sn.width_px, 33, 16384);
  r.integer(n, path, "height_px", sn.height_px, 33, 16384);
  if (static_cast<long long>(sn.width_px) * sn.height_px > 40'000'000) {
    r.error(n, path, "a " + std::to_string(sn.width_px) + "x" + std::to_string(sn.height_px) +
                         " px snapshot is more than 40 million px");
  }
  r.number(n, path, "trail_s", sn.trail_s, {NumberRule::Kind::NonNegative});
  r.boolean(n, path, "plots", sn.plots);
}

void read_metrics(StrictYamlReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node n = StrictYamlReader::get(root, "metrics");
  if (!n.IsDefined()) return;
  const std::string path = "metrics";
  if (!r.check_map(n, path, Keys{"convergence_v_tolerance", "too_close_m", "too_close_offset_m", "laps_center_m"})) {
    return;
  }
  MetricsSpec& m = s.metrics;
  r.number(n, path, "convergence_v_tolerance", m.convergence_v_tolerance, {NumberRule::Kind::Positive});
  r.number(n, path, "too_close_m", m.too_close_m, {NumberRule::Kind::NonNegative});
  r.number(n, path, "too_close_offset_m", m.too_close_offset_m);
  read_pair(r, n, path, "laps_center_m", m.laps_center_x_m, m.laps_center_y_m, {});
}

}  // namespace

void read_scenario_sections(StrictYamlReader& r, const YAML::Node& root, Scenario& s) {
  r.string(root, "", "name", s.name);
  r.string(root, "", "description", s.description);
  r.unsigned64(root, "", "seed", s.seed);
  read_arena(r, root, s);
  read_robots(r, root, s);
  // Sections that depend on the robot count are read only once the robots are known.
  if (!s.robots.empty()) {
    read_patrol(r, root, s);
    read_formation(r, root, s);
    read_controller(r, root, s);
  }
  read_obstacles(r, root, s);
  check_obstacle_delta_names(r, s);
  read_timing(r, root, s);
  read_kinematic(r, root, s);
  read_noise(r, root, s);
  read_disturbances(r, root, s);
  read_ground(r, root, s);
  read_snapshots(r, root, s);
  read_metrics(r, root, s);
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
              what + " " + shortest(step_s) + " s gives duration_s / step = " + shortest(T / step_s) +
                  " steps; a run takes at most 1e8 (a larger step or a shorter run)");
    }
  };
  using I = KinematicSpec::Integrator;
  if (s.kinematic.integrator == I::Adaptive) check("kinematic.max_step_s", s.kinematic.max_step_s, "max_step_s");
  if (s.kinematic.integrator == I::FixedStep) check("kinematic.fixed_step_s", s.kinematic.fixed_step_s, "fixed_step_s");
  const double physics_dt = s.timing.control_period_s / s.timing.physics_substeps;
  if (!(T / physics_dt <= kMaxRunSteps)) {
    const std::string key = r.knows("timing.physics_substeps") ? "timing.physics_substeps"
                            : r.knows("timing.physics_dt_s")   ? "timing.physics_dt_s"
                                                                : "timing.duration_s";
    r.error(r.location(key), key,
            "the physics step " + shortest(physics_dt) + " s gives " + shortest(T / physics_dt) +
                " physics steps; a run takes at most 1e8");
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
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g)", x, y);
  return buf;
}

// The physical range checks the physics world makes (engine/physics_world.cpp, validate_config;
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
    const RobotBodyParams& b = s.robots[i].body;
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
             who_for(caster_key) + ": the caster sphere must lie within the chassis footprint: |caster_offset_m| + caster_radius_m = " +
                 shortest(std::abs(b.caster_offset_m) + b.caster_radius_m) + " m is more than chassis_radius_m = " +
                 shortest(b.chassis_radius_m) + " m");
    } else {
      const bool same_side =
          b.chassis_com_x_m == 0.0 || ((b.chassis_com_x_m > 0.0) == (b.caster_offset_m > 0.0));
      if (!same_side || std::abs(b.chassis_com_x_m) >= std::abs(b.caster_offset_m)) {
        const std::string com_key = body_key("chassis_com_x_m");
        report(com_key,
               who_for(com_key) + ": the centre of mass (chassis_com_x_m = " + shortest(b.chassis_com_x_m) +
                   " m) must lie between the wheel axle and the caster (caster_offset_m = " +
                   shortest(b.caster_offset_m) + " m)");
      }
    }
  }

  // Ground patches: friction within Bullet's cap, no two overlapping.
  for (std::size_t i = 0; i < s.ground.patches.size() && !r.full(); ++i) {
    const FrictionPatch& p = s.ground.patches[i];
    const std::string pp = item_path("ground.patches", i);
    if (p.wheel_friction > 10.0) {
      report(first_known({pp + ".wheel_friction", pp}),
             "must be at most 10 (Bullet's friction cap), got " + shortest(p.wheel_friction));
    }
    for (std::size_t j = 0; j < i; ++j) {
      const FrictionPatch& q = s.ground.patches[j];
      if (p.x_min_m < q.x_max_m && q.x_min_m < p.x_max_m && p.y_min_m < q.y_max_m && q.y_min_m < p.y_max_m) {
        report(pp, "overlaps ground.patches[" + std::to_string(j + 1) +
                       "] (the wheel friction there would be ambiguous)");
      }
    }
  }

  // Robot placement: the chassis circle around the wheel axle (P minus the look-ahead L along the
  // heading) inside the arena, clear of the obstacle bodies and of the other robots.
  const Arena& a = s.arena;
  std::vector<Pose2> axle(s.robots.size());
  std::vector<bool> placed(s.robots.size(), false);
  for (std::size_t i = 0; i < s.robots.size() && !r.full(); ++i) {
    const RobotSpec& rb = s.robots[i];
    const std::string rp = item_path("robots", i);
    const std::string who = robot_label(s, i);
    const double L = rb.lookahead_m;
    const double R = rb.body.chassis_radius_m;
    axle[i] = Pose2{rb.initial.x_m - L * std::cos(rb.initial.theta_rad), rb.initial.y_m - L * std::sin(rb.initial.theta_rad),
                    rb.initial.theta_rad};
    const std::string where = "its chassis (radius " + shortest(R) + " m) around the wheel axle at " +
                              point_text(axle[i].x_m, axle[i].y_m) + " (P at " +
                              point_text(rb.initial.x_m, rb.initial.y_m) + " minus the look-ahead " + shortest(L) +
                              " m along the heading)";
    if (!std::isfinite(axle[i].x_m) || !std::isfinite(axle[i].y_m)) {
      report(first_known({rp + ".x_m", rp}), who + ": the wheel axle position " + point_text(axle[i].x_m, axle[i].y_m) +
                                                 " is not finite (P at " + point_text(rb.initial.x_m, rb.initial.y_m) +
                                                 ", look-ahead " + shortest(L) + " m)");
      continue;
    }
    if (!(axle[i].x_m - R >= a.x_min_m && axle[i].x_m + R <= a.x_max_m && axle[i].y_m - R >= a.y_min_m &&
          axle[i].y_m + R <= a.y_max_m)) {
      const bool x_out = !(axle[i].x_m - R >= a.x_min_m && axle[i].x_m + R <= a.x_max_m);
      report(first_known({rp + (x_out ? ".x_m" : ".y_m"), rp}),
             who + ": " + where + " is not inside the arena [" + shortest(a.x_min_m) + ", " + shortest(a.x_max_m) +
                 "] x [" + shortest(a.y_min_m) + ", " + shortest(a.y_max_m) + "]");
      continue;
    }
    placed[i] = true;
    for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
      const double d = circle_obstacle_distance(axle[i].x_m, axle[i].y_m, R, s.obstacles[k].geometry);
      if (d < 0.0) {
        report(rp, who + ": " + where + " overlaps the body of obstacle '" + s.obstacles[k].name + "' (obstacles[" +
                       std::to_string(k + 1) + "]) by " + shortest(-d) + " m");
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
               point_text(axle[i].x_m, axle[i].y_m) + " and " + point_text(axle[j].x_m, axle[j].y_m) +
               " overlap by " + shortest(-d) + " m");
  }
}

}  // namespace hybridnav::worlds
