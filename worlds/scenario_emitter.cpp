#include "worlds/scenario_emitter.hpp"

#include "worlds/scenario_field_io.hpp"

#include <yaml-cpp/yaml.h>
#include <algorithm>

namespace hybridnav::worlds {

using controller::Rational;

namespace {

using Hook = std::function<void(YAML::Emitter&, std::string_view)>;

void emit_parameter(YAML::Emitter& e, const controller::ParameterRange& p) {
  e << YAML::Flow;
  emit_section(e, parameter_fields(), p);
}

void emit_poly_list(YAML::Emitter& e, const std::vector<PolynomialText>& list) {
  e << YAML::BeginSeq;
  for (const auto& p : list) e << YAML::DoubleQuoted << p.text;
  e << YAML::EndSeq;
}

void emit_poly_matrix(YAML::Emitter& e, const std::vector<std::vector<PolynomialText>>& m) {
  e << YAML::BeginSeq;
  for (const auto& row : m) {
    e << YAML::Flow << YAML::BeginSeq;
    for (const auto& p : row) e << YAML::DoubleQuoted << p.text;
    e << YAML::EndSeq;
  }
  e << YAML::EndSeq;
}

void emit_weight_matrix(YAML::Emitter& e, const WeightMatrixSettings& w, std::size_t n_robots) {
  using WK = WeightMatrixSettings::Kind;
  auto qs = [](const Rational& q) { return controller::to_string(q); };
  if (w.kind == WK::Identity) {
    e << "identity";
  } else if (w.kind == WK::Scalar) {
    e << YAML::DoubleQuoted << qs(w.values.at(0));
  } else if (w.kind == WK::Diagonal) {
    e << YAML::BeginMap << YAML::Key << "diagonal" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& q : w.values) e << YAML::DoubleQuoted << qs(q);
    e << YAML::EndSeq << YAML::EndMap;
  } else {
    const std::size_t dim = w.kind == WK::AgentBlocks ? n_robots : 2 * n_robots;
    e << YAML::BeginMap << YAML::Key << (w.kind == WK::AgentBlocks ? "agent_blocks" : "full") << YAML::Value
      << YAML::BeginSeq;
    for (std::size_t i = 0; i < dim; ++i) {
      e << YAML::Flow << YAML::BeginSeq;
      for (std::size_t j = 0; j < dim; ++j) e << YAML::DoubleQuoted << qs(w.values.at(i * dim + j));
      e << YAML::EndSeq;
    }
    e << YAML::EndSeq << YAML::EndMap;
  }
}

void emit_controller(YAML::Emitter& e, const Scenario& s) {
  const ControllerSettings& c = s.controller;
  const controller::HybridSettings& h = c.hybrid;
  const Hook custom = [&](YAML::Emitter& out, std::string_view key) {
    if (key == "gamma1" || key == "gamma2") {
      out << YAML::Key << std::string(key) << YAML::Value;
      emit_parameter(out, key == "gamma1" ? h.gamma1 : h.gamma2);
    } else if (key == "chi") {
      out << YAML::Key << "chi" << YAML::Value << YAML::BeginSeq;
      for (const auto& p : h.chi) emit_parameter(out, p);
      out << YAML::EndSeq;
    } else if (key == "b_min") {
      out << YAML::Key << "b_min" << YAML::Value;
      if (h.b_min_choice == controller::BMinChoice::Value) {
        out << common::yaml_float_text(h.b_min_value);
      } else {
        out << (h.b_min_choice == controller::BMinChoice::Initial ? "initial" : "target");
      }
    } else if (key == "W") {
      out << YAML::Key << "W" << YAML::Value;
      emit_weight_matrix(out, c.weight_matrix, s.robots.size());
    } else if (key == "explicit" && c.explicit_design) {
      const ExplicitDesignSettings& d = *c.explicit_design;
      out << YAML::Key << "explicit" << YAML::Value << YAML::BeginMap;
      if (!d.f_b.empty() || !d.lambda.empty()) {  // g alone: f_b and Lambda from the closed form
        out << YAML::Key << "f_b" << YAML::Value;
        emit_poly_list(out, d.f_b);
      }
      out << YAML::Key << "g" << YAML::Value;
      emit_poly_matrix(out, d.g);
      if (!d.f_b.empty() || !d.lambda.empty()) {
        out << YAML::Key << "Lambda" << YAML::Value;
        emit_poly_matrix(out, d.lambda);
      }
      out << YAML::EndMap;
    } else if (key == "local_barrier") {
      const LocalBarrierScenarioSettings& lb = c.local_barrier;
      const bool written = lb.margin_m || lb.pair_delta_m2 || !lb.obstacle_delta.empty() ||
                           lb.scope != LocalBarrierScope::Auto || lb.swirl_kappa || lb.slide_kappa ||
                           lb.yield_release != YieldRelease::Auto;
      if (h.barrier != controller::BarrierKind::Local && !written) {
        return;
      }
      out << YAML::Key << "local_barrier" << YAML::Value;
      emit_section(out, local_barrier_fields(), lb, [&](YAML::Emitter& o, std::string_view) {
        if (lb.obstacle_delta.empty()) return;
        o << YAML::Key << "obstacle_delta" << YAML::Value << YAML::BeginMap;
        for (const auto& [name, v] : lb.obstacle_delta)
          o << YAML::Key << name << YAML::Value << common::yaml_float_text(v);
        o << YAML::EndMap;
      });
    } else if (key == "si_to_uni") {
      out << YAML::Key << "si_to_uni" << YAML::Value;
      emit_section(out, si_to_uni_fields(), c.baseline);
    } else if (key == "barrier_certificate") {
      out << YAML::Key << "barrier_certificate" << YAML::Value;
      emit_section(out, barrier_certificate_fields(), c.barrier_certificate);
    } else if (key == "orca") {
      out << YAML::Key << "orca" << YAML::Value;
      emit_section(out, orca_fields(), c.orca);
    }
  };
  emit_section(e, controller_fields(), c, custom);
}

void emit_robot(YAML::Emitter& e, const ScenarioRobot& r) {
  emit_section(e, robot_fields(), r, [&](YAML::Emitter& out, std::string_view key) {
    if (key != "body") return;
    out << YAML::Key << "body" << YAML::Value;
    emit_section(out, body_fields(), r.body);
  });
}

void emit_obstacle(YAML::Emitter& e, const ScenarioObstacle& o) {
  emit_section(e, obstacle_fields(), o, [&](YAML::Emitter& out, std::string_view key) {
    if (key == "boundary") {
      out << YAML::Key << "boundary" << YAML::Value << YAML::DoubleQuoted << o.boundary.text;
    } else if (key == "geometry") {
      out << YAML::Key << "geometry" << YAML::Value;
      emit_section(out, geometry_fields(), o.geometry);
    }
  });
}

}  // namespace

std::string emit_scenario(const Scenario& s) {
  YAML::Emitter e;
  const Hook sections = [&](YAML::Emitter& out, std::string_view key) {
    if (key == "version") {
      out << YAML::Key << "version" << YAML::Value << s.version;
    } else if (key == "seed") {
      out << YAML::Key << "seed" << YAML::Value << s.seed;
    } else if (key == "arena") {
      out << YAML::Key << "arena" << YAML::Value;
      emit_section(out, arena_fields(), s.arena);
    } else if (key == "robots") {  // robot_defaults is not written: every robot has its values
      out << YAML::Key << "robots" << YAML::Value << YAML::BeginSeq;
      for (const auto& r : s.robots) emit_robot(out, r);
      out << YAML::EndSeq;
    } else if (key == "patrol") {
      out << YAML::Key << "patrol" << YAML::Value << YAML::BeginSeq;
      for (const auto& p : s.patrol) {
        out << YAML::BeginMap << YAML::Key << "robots" << YAML::Value << YAML::Flow << YAML::BeginSeq;
        for (auto i : p.robots) out << i + 1;
        out << YAML::EndSeq << YAML::Key << "polynomials" << YAML::Value;
        emit_poly_list(out, p.polynomials);
        out << YAML::EndMap;
      }
      out << YAML::EndSeq;
    } else if (key == "formation") {
      out << YAML::Key << "formation" << YAML::Value;
      emit_poly_list(out, s.formation);
    } else if (key == "obstacles") {
      out << YAML::Key << "obstacles" << YAML::Value << YAML::BeginSeq;
      for (const auto& o : s.obstacles) emit_obstacle(out, o);
      out << YAML::EndSeq;
    } else if (key == "controller") {
      out << YAML::Key << "controller" << YAML::Value;
      emit_controller(out, s);
    } else if (key == "timing") {
      out << YAML::Key << "timing" << YAML::Value;
      emit_section(out, timing_fields(), s.timing);  // physics_dt_s is written as physics_substeps
    } else if (key == "kinematic") {
      out << YAML::Key << "kinematic" << YAML::Value;
      emit_section(out, kinematic_fields(), s.kinematic);
    } else if (key == "noise") {
      out << YAML::Key << "noise" << YAML::Value;
      emit_section(out, noise_fields(), s.noise);
    } else if (key == "estimation") {
      // Only when set: scenario.yaml of a run without estimation stays as it was.
      const EstimationSettings none{};
      const auto& fields = estimation_fields();
      if (std::all_of(fields.begin(), fields.end(),
                      [&](const auto& f) { return field_value_text(f, s.estimation) == field_value_text(f, none); })) {
        return;
      }
      out << YAML::Key << "estimation" << YAML::Value;
      emit_section(out, estimation_fields(), s.estimation);
    } else if (key == "disturbances") {
      out << YAML::Key << "disturbances" << YAML::Value << YAML::BeginSeq;
      for (const auto& d : s.disturbances) {
        out << YAML::Flow;
        emit_section(out, disturbance_fields(), d, [&](YAML::Emitter& o, std::string_view) {
          o << YAML::Key << "robot" << YAML::Value << d.robot + 1;
        });
      }
      out << YAML::EndSeq;
    } else if (key == "segments") {
      if (s.segments.empty()) return;  // scenario.yaml of a scenario without segments stays as it was
      out << YAML::Key << "segments" << YAML::Value << YAML::BeginSeq;
      for (const auto& w : s.segments) {
        out << YAML::Flow;
        emit_section(out, segment_fields(), w);
      }
      out << YAML::EndSeq;
    } else if (key == "ground") {
      out << YAML::Key << "ground" << YAML::Value;
      emit_section(out, ground_fields(), s.ground, [&](YAML::Emitter& o, std::string_view) {
        o << YAML::Key << "patches" << YAML::Value << YAML::BeginSeq;
        for (const auto& p : s.ground.patches) {
          o << YAML::Flow;
          emit_section(o, patch_fields(), p);
        }
        o << YAML::EndSeq;
      });
    } else if (key == "snapshots") {
      out << YAML::Key << "snapshots" << YAML::Value;
      emit_section(out, snapshot_fields(), s.snapshots, [&](YAML::Emitter& o, std::string_view) {
        o << YAML::Key << "times_s" << YAML::Value << YAML::Flow << YAML::BeginSeq;
        for (double t : s.snapshots.times_s) o << common::yaml_float_text(t);
        o << YAML::EndSeq;
      });
    } else if (key == "metrics") {
      out << YAML::Key << "metrics" << YAML::Value;
      emit_section(out, metrics_fields(), s.metrics);
    }
  };
  emit_section(e, top_level_fields(), s, sections);
  return std::string(e.c_str()) + "\n";
}

}  // namespace hybridnav::worlds
