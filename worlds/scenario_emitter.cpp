#include "worlds/scenario_emitter.hpp"

#include "worlds/strict_yaml_reader.hpp"

#include <yaml-cpp/yaml.h>

namespace hybridnav::worlds {

using controller::Rational;

namespace {

void emit_number(YAML::Emitter& e, double v) { e << YAML::Value << shortest(v); }

void emit_parameter(YAML::Emitter& e, const ParameterSpec& p) {
  e << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "min"; emit_number(e, p.min);
  e << YAML::Key << "max"; emit_number(e, p.max);
  e << YAML::Key << "initial"; emit_number(e, p.initial);
  e << YAML::Key << "weight"; emit_number(e, p.weight);
  e << YAML::Key << "target"; emit_number(e, p.target);
  e << YAML::EndMap;
}

void emit_body(YAML::Emitter& e, const RobotBodyParams& b) {
  e << YAML::BeginMap;
  const std::pair<const char*, double> fields[] = {
      {"chassis_radius_m", b.chassis_radius_m}, {"chassis_height_m", b.chassis_height_m},
      {"chassis_clearance_m", b.chassis_clearance_m}, {"chassis_mass_kg", b.chassis_mass_kg},
      {"wheel_radius_m", b.wheel_radius_m}, {"wheel_mass_kg", b.wheel_mass_kg},
      {"axle_length_m", b.axle_length_m}, {"caster_radius_m", b.caster_radius_m},
      {"caster_offset_m", b.caster_offset_m}, {"wheel_speed_max_radps", b.wheel_speed_max_radps},
      {"wheel_torque_max_Nm", b.wheel_torque_max_Nm}, {"v_max_mps", b.v_max_mps},
      {"omega_max_radps", b.omega_max_radps}, {"chassis_com_x_m", b.chassis_com_x_m},
      {"chassis_friction", b.chassis_friction}};
  for (const auto& [k, v] : fields) {
    e << YAML::Key << k;
    emit_number(e, v);
  }
  e << YAML::EndMap;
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

}  // namespace

std::string emit_scenario(const Scenario& s) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "version" << YAML::Value << s.version;
  e << YAML::Key << "name" << YAML::Value << YAML::DoubleQuoted << s.name;
  e << YAML::Key << "description" << YAML::Value << YAML::DoubleQuoted << s.description;
  e << YAML::Key << "seed" << YAML::Value << s.seed;

  e << YAML::Key << "arena" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "x_min_m"; emit_number(e, s.arena.x_min_m);
  e << YAML::Key << "x_max_m"; emit_number(e, s.arena.x_max_m);
  e << YAML::Key << "y_min_m"; emit_number(e, s.arena.y_min_m);
  e << YAML::Key << "y_max_m"; emit_number(e, s.arena.y_max_m);
  e << YAML::Key << "walls" << YAML::Value << (s.arena.walls ? "true" : "false");
  e << YAML::Key << "wall_height_m"; emit_number(e, s.arena.wall_height_m);
  e << YAML::Key << "wall_thickness_m"; emit_number(e, s.arena.wall_thickness_m);
  e << YAML::EndMap;

  e << YAML::Key << "robots" << YAML::Value << YAML::BeginSeq;
  for (const auto& r : s.robots) {
    e << YAML::BeginMap;
    if (!r.name.empty()) e << YAML::Key << "name" << YAML::Value << YAML::DoubleQuoted << r.name;
    e << YAML::Key << "x_m"; emit_number(e, r.initial.x_m);
    e << YAML::Key << "y_m"; emit_number(e, r.initial.y_m);
    e << YAML::Key << "theta_rad"; emit_number(e, r.initial.theta_rad);
    e << YAML::Key << "collision_radius_m"; emit_number(e, r.collision_radius_m);
    e << YAML::Key << "lookahead_m"; emit_number(e, r.lookahead_m);
    e << YAML::Key << "body" << YAML::Value;
    emit_body(e, r.body);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;

  e << YAML::Key << "patrol" << YAML::Value << YAML::BeginSeq;
  for (const auto& p : s.patrol) {
    e << YAML::BeginMap << YAML::Key << "robots" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (auto i : p.robots) e << i + 1;
    e << YAML::EndSeq << YAML::Key << "polynomials" << YAML::Value << YAML::BeginSeq;
    for (const auto& q : p.polynomials) e << YAML::DoubleQuoted << q.text;
    e << YAML::EndSeq << YAML::EndMap;
  }
  e << YAML::EndSeq;

  e << YAML::Key << "formation" << YAML::Value << YAML::BeginSeq;
  for (const auto& q : s.formation) e << YAML::DoubleQuoted << q.text;
  e << YAML::EndSeq;

  e << YAML::Key << "obstacles" << YAML::Value << YAML::BeginSeq;
  for (const auto& o : s.obstacles) {
    e << YAML::BeginMap;
    e << YAML::Key << "name" << YAML::Value << YAML::DoubleQuoted << o.name;
    e << YAML::Key << "boundary" << YAML::Value << YAML::DoubleQuoted << o.boundary.text;
    e << YAML::Key << "free_side" << YAML::Value
      << (o.free_side == FreeSide::Initial ? "initial" : o.free_side == FreeSide::Positive ? "positive" : "negative");
    const auto& g = o.geometry;
    e << YAML::Key << "geometry" << YAML::Value << YAML::BeginMap;
    using K = ObstacleGeometry::Kind;
    e << YAML::Key << "type" << YAML::Value
      << (g.kind == K::None ? "none" : g.kind == K::Box ? "box" : g.kind == K::Disc ? "disc" : "ellipse");
    if (g.kind != K::None) {
      e << YAML::Key << "center_m" << YAML::Value << YAML::Flow << YAML::BeginSeq << shortest(g.center_x_m)
        << shortest(g.center_y_m) << YAML::EndSeq;
      e << YAML::Key << "height_m"; emit_number(e, g.height_m);
    }
    if (g.kind == K::Box) {
      e << YAML::Key << "size_m" << YAML::Value << YAML::Flow << YAML::BeginSeq << shortest(g.size_x_m)
        << shortest(g.size_y_m) << YAML::EndSeq;
    }
    if (g.kind == K::Disc) {
      e << YAML::Key << "radius_m"; emit_number(e, g.radius_m);
    }
    if (g.kind == K::Ellipse) {
      e << YAML::Key << "radii_m" << YAML::Value << YAML::Flow << YAML::BeginSeq << shortest(g.radius_x_m)
        << shortest(g.radius_y_m) << YAML::EndSeq;
    }
    if (g.kind == K::Box || g.kind == K::Ellipse) {
      e << YAML::Key << "yaw_rad"; emit_number(e, g.yaw_rad);
    }
    e << YAML::EndMap << YAML::EndMap;
  }
  e << YAML::EndSeq;

  const ControllerSpec& c = s.controller;
  e << YAML::Key << "controller" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "type" << YAML::Value << std::string(controller::to_string(c.type));
  e << YAML::Key << "mu"; emit_number(e, c.mu);
  e << YAML::Key << "gamma1" << YAML::Value; emit_parameter(e, c.gamma1);
  e << YAML::Key << "gamma2" << YAML::Value; emit_parameter(e, c.gamma2);
  e << YAML::Key << "chi" << YAML::Value << YAML::BeginSeq;
  for (const auto& p : c.chi) emit_parameter(e, p);
  e << YAML::EndSeq;
  e << YAML::Key << "chi_mode" << YAML::Value << controller::to_string(c.chi_mode);
  e << YAML::Key << "chi_arrival_distance_m"; emit_number(e, c.chi_arrival_distance_m);
  e << YAML::Key << "b_min" << YAML::Value;
  if (c.b_min_mode == BMinMode::Value) {
    e << shortest(c.b_min_value);
  } else {
    e << (c.b_min_mode == BMinMode::Initial ? "initial" : "target");
  }
  e << YAML::Key << "W" << YAML::Value;
  {
    using WK = WeightMatrixSpec::Kind;
    const auto& w = c.weight_matrix;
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
      const std::size_t dim = w.kind == WK::AgentBlocks ? s.robots.size() : 2 * s.robots.size();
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
  if (c.explicit_design) {
    e << YAML::Key << "explicit" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "f_b" << YAML::Value << YAML::BeginSeq;
    for (const auto& p : c.explicit_design->f_b) e << YAML::DoubleQuoted << p.text;
    e << YAML::EndSeq;
    e << YAML::Key << "g" << YAML::Value;
    emit_poly_matrix(e, c.explicit_design->g);
    e << YAML::Key << "Lambda" << YAML::Value;
    emit_poly_matrix(e, c.explicit_design->lambda);
    e << YAML::EndMap;
  }
  e << YAML::Key << "dwell_time_s"; emit_number(e, c.dwell_time_s);
  e << YAML::Key << "jump_v_tolerance"; emit_number(e, c.jump_v_tolerance);
  e << YAML::Key << "velocity_scaling" << YAML::Value
    << (c.velocity_scaling == VelocityScaling::SlowOnly ? "slow_only" : "to_limit");
  e << YAML::Key << "speed_fraction"; emit_number(e, c.speed_fraction);
  e << YAML::Key << "barrier" << YAML::Value << (c.barrier == BarrierKind::Product ? "product" : "local");
  if (c.barrier == BarrierKind::Local || c.local_barrier.margin_m || c.local_barrier.pair_delta_m2 ||
      !c.local_barrier.obstacle_delta.empty()) {
    e << YAML::Key << "local_barrier" << YAML::Value << YAML::BeginMap;
    if (c.local_barrier.margin_m) {
      e << YAML::Key << "margin_m"; emit_number(e, *c.local_barrier.margin_m);
    }
    if (c.local_barrier.pair_delta_m2) {
      e << YAML::Key << "pair_delta_m2"; emit_number(e, *c.local_barrier.pair_delta_m2);
    }
    if (!c.local_barrier.obstacle_delta.empty()) {
      e << YAML::Key << "obstacle_delta" << YAML::Value << YAML::BeginMap;
      for (const auto& [name, v] : c.local_barrier.obstacle_delta) {
        e << YAML::Key << name; emit_number(e, v);
      }
      e << YAML::EndMap;
    }
    e << YAML::EndMap;
  }
  e << YAML::Key << "tuning" << YAML::Value << (c.tuning == Tuning::Manual ? "manual" : "auto");
  e << YAML::Key << "task_gain"; emit_number(e, c.baseline.task_gain);
  e << YAML::Key << "unicycle_map" << YAML::Value
    << (c.baseline.unicycle_map == UnicycleMap::FeedbackLinearization ? "feedback_linearization" : "si_to_uni");
  e << YAML::Key << "si_to_uni" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "gain"; emit_number(e, c.baseline.si_to_uni_gain);
  e << YAML::Key << "angular_limit_rad_s"; emit_number(e, c.baseline.si_to_uni_angular_limit_rad_s);
  e << YAML::EndMap;
  e << YAML::Key << "barrier_certificate" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "gamma"; emit_number(e, c.barrier_certificate.gamma);
  e << YAML::Key << "safety_radius_m"; emit_number(e, c.barrier_certificate.safety_radius_m);
  e << YAML::Key << "max_speed_mps"; emit_number(e, c.barrier_certificate.max_speed_mps);
  e << YAML::EndMap;
  e << YAML::Key << "orca" << YAML::Value << YAML::BeginMap;
  if (c.orca.radius_m) {
    e << YAML::Key << "radius_m"; emit_number(e, *c.orca.radius_m);
  }
  e << YAML::Key << "time_horizon_s"; emit_number(e, c.orca.time_horizon_s);
  e << YAML::Key << "obstacle_time_horizon_s"; emit_number(e, c.orca.obstacle_time_horizon_s);
  e << YAML::Key << "neighbor_distance_m"; emit_number(e, c.orca.neighbor_distance_m);
  e << YAML::Key << "max_speed_mps"; emit_number(e, c.orca.max_speed_mps);
  e << YAML::Key << "keep_right_rad"; emit_number(e, c.orca.keep_right_rad);
  e << YAML::EndMap;
  e << YAML::EndMap;

  e << YAML::Key << "timing" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "duration_s"; emit_number(e, s.timing.duration_s);
  e << YAML::Key << "control_period_s"; emit_number(e, s.timing.control_period_s);
  e << YAML::Key << "physics_profile" << YAML::Value
    << (s.timing.physics_profile == PhysicsProfile::Reference ? "reference" : "fast");
  e << YAML::Key << "physics_substeps" << YAML::Value << s.timing.physics_substeps;
  e << YAML::Key << "solver_iterations" << YAML::Value << s.timing.solver_iterations;
  e << YAML::Key << "output_period_s"; emit_number(e, s.timing.output_period_s);
  e << YAML::EndMap;

  e << YAML::Key << "kinematic" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "model" << YAML::Value << (s.kinematic.model == KinematicSpec::Model::Point ? "point" : "unicycle");
  e << YAML::Key << "integrator" << YAML::Value
    << (s.kinematic.integrator == KinematicSpec::Integrator::Adaptive    ? "adaptive"
        : s.kinematic.integrator == KinematicSpec::Integrator::FixedStep ? "fixed_step"
                                                                          : "sampled");
  e << YAML::Key << "rel_tol"; emit_number(e, s.kinematic.rel_tol);
  e << YAML::Key << "abs_tol"; emit_number(e, s.kinematic.abs_tol);
  e << YAML::Key << "max_step_s"; emit_number(e, s.kinematic.max_step_s);
  e << YAML::Key << "fixed_step_s"; emit_number(e, s.kinematic.fixed_step_s);
  e << YAML::EndMap;

  e << YAML::Key << "noise" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "pose_sigma_m"; emit_number(e, s.noise.pose_sigma_m);
  e << YAML::Key << "heading_sigma_rad"; emit_number(e, s.noise.heading_sigma_rad);
  e << YAML::Key << "delay_ticks" << YAML::Value << s.noise.delay_ticks;
  e << YAML::Key << "wheel_gain_sigma"; emit_number(e, s.noise.wheel_gain_sigma);
  e << YAML::Key << "wheel_bias_sigma_radps"; emit_number(e, s.noise.wheel_bias_sigma_radps);
  e << YAML::Key << "wheel_radius_sigma"; emit_number(e, s.noise.wheel_radius_sigma);
  e << YAML::Key << "axle_length_sigma"; emit_number(e, s.noise.axle_length_sigma);
  e << YAML::Key << "push_rate_per_s"; emit_number(e, s.noise.push_rate_per_s);
  e << YAML::Key << "push_impulse_Ns"; emit_number(e, s.noise.push_impulse_Ns);
  e << YAML::EndMap;

  e << YAML::Key << "disturbances" << YAML::Value << YAML::BeginSeq;
  for (const auto& d : s.disturbances) {
    e << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "t_s"; emit_number(e, d.t_s);
    e << YAML::Key << "robot" << YAML::Value << d.robot + 1;
    e << YAML::Key << "impulse_Ns" << YAML::Value << YAML::Flow << YAML::BeginSeq << shortest(d.impulse_x_Ns)
      << shortest(d.impulse_y_Ns) << YAML::EndSeq;
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;

  e << YAML::Key << "ground" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "wheel_friction"; emit_number(e, s.ground.wheel_friction);
  e << YAML::Key << "contact_model" << YAML::Value
    << (s.ground.contact_model == WheelContactModel::Creep ? "creep" : "coulomb");
  e << YAML::Key << "slip_stiffness_N_per_mps"; emit_number(e, s.ground.slip_stiffness_N_per_mps);
  e << YAML::Key << "patches" << YAML::Value << YAML::BeginSeq;
  for (const auto& p : s.ground.patches) {
    e << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "x_min_m"; emit_number(e, p.x_min_m);
    e << YAML::Key << "x_max_m"; emit_number(e, p.x_max_m);
    e << YAML::Key << "y_min_m"; emit_number(e, p.y_min_m);
    e << YAML::Key << "y_max_m"; emit_number(e, p.y_max_m);
    e << YAML::Key << "wheel_friction"; emit_number(e, p.wheel_friction);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;

  e << YAML::Key << "snapshots" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "times_s" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double t : s.snapshots.times_s) e << shortest(t);
  e << YAML::EndSeq;
  e << YAML::Key << "width_px" << YAML::Value << s.snapshots.width_px;
  e << YAML::Key << "height_px" << YAML::Value << s.snapshots.height_px;
  e << YAML::Key << "trail_s"; emit_number(e, s.snapshots.trail_s);
  if (s.snapshots.plots) e << YAML::Key << "plots" << YAML::Value << true;  // only when set: older runs' files stay as they were
  e << YAML::EndMap;

  e << YAML::Key << "metrics" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "convergence_v_tolerance"; emit_number(e, s.metrics.convergence_v_tolerance);
  e << YAML::Key << "too_close_m"; emit_number(e, s.metrics.too_close_m);
  e << YAML::Key << "too_close_offset_m"; emit_number(e, s.metrics.too_close_offset_m);
  e << YAML::Key << "laps_center_m" << YAML::Value << YAML::Flow << YAML::BeginSeq << shortest(s.metrics.laps_center_x_m)
    << shortest(s.metrics.laps_center_y_m) << YAML::EndSeq;
  e << YAML::EndMap;

  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace hybridnav::worlds
