#include "engine/physics_run.hpp"

#include "controller/unicycle.hpp"
#include "robots/diff_drive_robot.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hybridnav::engine {

std::vector<std::string> physics_trajectory_columns() {
  return {"t_s",
          "robot",
          "x_m",
          "y_m",
          "theta_rad",
          "v_mps",
          "omega_radps",
          "axle_x_m",
          "axle_y_m",
          "measured_x_m",
          "measured_y_m",
          "measured_theta_rad",
          "v_cmd_mps",
          "omega_cmd_radps",
          "wheel_cmd_left_radps",
          "wheel_cmd_right_radps",
          "wheel_left_radps",
          "wheel_right_radps"};
}

robots::PhysicsWorldSettings physics_config(const worlds::Scenario& s) {
  robots::PhysicsWorldSettings c;
  c.arena = s.arena;
  c.ground = s.ground;
  for (const auto& o : s.obstacles) c.obstacles.push_back(robots::NamedObstacle{o.name, o.geometry});
  for (std::size_t i = 0; i < s.segments.size(); ++i) {  // thin walls, after the scenario's obstacles
    c.obstacles.push_back(
        robots::NamedObstacle{"segment " + std::to_string(i + 1), worlds::segment_geometry(s.segments[i])});
  }
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const auto& r = s.robots[i];
    robots::RobotPlacement p;
    p.name = r.name.empty() ? "robot " + std::to_string(i + 1) : r.name;
    p.body = r.body;
    p.axle_pose.x_m = r.initial.x_m - r.lookahead_m * std::cos(r.initial.theta_rad);
    p.axle_pose.y_m = r.initial.y_m - r.lookahead_m * std::sin(r.initial.theta_rad);
    p.axle_pose.theta_rad = r.initial.theta_rad;
    c.robots.push_back(p);
  }
  c.dt_s = s.timing.control_period_s / s.timing.physics_substeps;
  c.solver_iterations = s.timing.solver_iterations;
  // The fast profile's robot is the rigid body, which needs the creep contact; the reference
  // profile and the Coulomb contact keep the multibody (docs/physics.md).
  c.body_model = s.timing.physics_profile == worlds::PhysicsProfile::Fast &&
                         s.ground.contact_model == worlds::WheelContactModel::Creep
                     ? robots::BodyModel::Rigid
                     : robots::BodyModel::Multibody;
  c.calibrations = draw_calibration_errors(s);  // the built bodies' model errors
  return c;
}

namespace {

std::tuple<int, std::size_t, std::size_t> key_of(const robots::ContactEvent& c) {
  return {static_cast<int>(c.kind), c.robot_a, c.kind == robots::PairKind::RobotRobot ? c.robot_b : c.static_body};
}

}  // namespace

PhysicsRun::PhysicsRun(const worlds::Scenario& s, const ControllerSetup& setup, std::vector<RunEvent>& events,
                       RunMetrics& metrics)
    : SteppedRun(RunMode::Physics, s, setup, s.noise.sensing, events, metrics),
      model_(controller_.model()),
      substeps_(s.timing.physics_substeps),
      world_(physics_config(s)),
      p_true_(2 * n_),
      theta_true_(n_),
      axle_(2 * n_),
      centres_(2 * n_),
      wheel_cmd_(n_),
      saturated_(n_, 0),
      slip_monitor_(n_) {
  schedule_pushes(s, world_);
  if (estimation_enabled(s)) {
    std::vector<controller::DriveGeometry> truth;
    for (std::size_t i = 0; i < n_; ++i) {
      const auto& r = world_.robot(i);
      truth.push_back({r.actual_wheel_radius_m(0), r.actual_wheel_radius_m(1), r.actual_axle_length_m()});
    }
    estimation_.emplace(s, std::move(truth));
    sense_stage().set_estimator(&*estimation_);
  }
  // Wheel noise streams, one per robot and wheel (the sense step has the pose and heading ones).
  for (std::size_t i = 0; i < n_; ++i) {
    const std::string r = std::to_string(i + 1);
    for (const char* side : {"left", "right"}) {
      const std::string w = r + "/" + side;
      gain_noise_.emplace_back(common::stream_seed(s.seed, "wheel_gain/" + w));
      common::GaussianStream bias(common::stream_seed(s.seed, "wheel_bias/" + w));
      wheel_bias_.push_back(bias.normal(0.0, s.noise.actuation.wheel_bias_sigma_radps));
    }
  }
}

void PhysicsRun::read_true() {
  for (std::size_t i = 0; i < n_; ++i) {
    const worlds::Pose2 a = world_.robot(i).pose();
    const double L = s_.robots[i].lookahead_m;
    axle_[2 * i] = a.x_m;
    axle_[2 * i + 1] = a.y_m;
    theta_true_[i] = a.theta_rad;
    p_true_[2 * i] = a.x_m + L * std::cos(a.theta_rad);
    p_true_[2 * i + 1] = a.y_m + L * std::sin(a.theta_rad);
  }
}

void PhysicsRun::measure_true() {
  metrics_.observe(t_, p_true_, events_);
  // Robotarium-style checks on the robots' centres.
  bool close = false;
  const double o = s_.metrics.too_close_offset_m;
  const double limit = s_.metrics.too_close_m;
  for (std::size_t i = 0; i < n_; ++i) {  // the offset centres, once per robot
    centres_[2 * i] = axle_[2 * i] + o * std::cos(theta_true_[i]);
    centres_[2 * i + 1] = axle_[2 * i + 1] + o * std::sin(theta_true_[i]);
  }
  for (std::size_t i = 0; i < n_ && !close; ++i) {
    for (std::size_t j = i + 1; j < n_; ++j) {
      const double dx = centres_[2 * i] - centres_[2 * j];
      const double dy = centres_[2 * i + 1] - centres_[2 * j + 1];
      if (dx * dx + dy * dy > 1.000001 * limit * limit) continue;  // clearly apart: no hypot
      if (std::hypot(dx, dy) < limit) {
        close = true;
        break;
      }
    }
  }
  counters_.too_close_steps += close ? 1 : 0;
  bool out = false;
  for (std::size_t i = 0; i < n_; ++i) {
    out = out || axle_[2 * i] < s_.arena.x_min_m || axle_[2 * i] > s_.arena.x_max_m ||
          axle_[2 * i + 1] < s_.arena.y_min_m || axle_[2 * i + 1] > s_.arena.y_max_m;
  }
  counters_.outside_arena_steps += out ? 1 : 0;
  const robots::BodyDistance d = world_.min_body_distance();
  if (d.distance_m < counters_.min_body.distance_m) counters_.min_body = d;
}

void PhysicsRun::actuate(std::span<const controller::WheelSpeeds> wheels) {
  if (decided_) controller_events_.record(t_, cmd_, state_, metrics_, events_);
  // Actuate: wheel noise, then the motors, which clip each wheel once (counted here).
  bool tick_over = false;
  for (std::size_t i = 0; i < n_; ++i) {
    const auto& body = s_.robots[i].body;
    wheel_cmd_[i] = wheels[i];
    // Wheels other than the decision's own are taken as meant for the nominal body (Python's, the facade's).
    const bool calibrated = estimation_ && estimation_->calibrating();
    if (!decided_) {
      cmd_.unicycle[i] = controller::from_wheel_speeds(wheels[i], body.wheel_radius_m, body.axle_length_m);
      if (calibrated) wheel_cmd_[i] = estimation_->wheels(i, cmd_.unicycle[i]);
    } else {
      const controller::WheelSpeeds own =
          calibrated ? estimation_->wheels(i, cmd_.unicycle[i])
                     : controller::wheel_speeds(cmd_.unicycle[i], body.wheel_radius_m, body.axle_length_m);
      if (own.left_radps != wheels[i].left_radps || own.right_radps != wheels[i].right_radps) {
        cmd_.unicycle[i] = controller::from_wheel_speeds(wheels[i], body.wheel_radius_m, body.axle_length_m);
        if (calibrated) wheel_cmd_[i] = estimation_->wheels(i, cmd_.unicycle[i]);
      }
    }
    if (estimation_) estimation_->record(tick_, i, wheel_cmd_[i]);
    double left = wheel_cmd_[i].left_radps;
    double right = wheel_cmd_[i].right_radps;
    if (s_.noise.actuation.wheel_gain_sigma > 0 || s_.noise.actuation.wheel_bias_sigma_radps > 0) {
      left = gain_noise_[2 * i].normal(1.0, s_.noise.actuation.wheel_gain_sigma) * (left + wheel_bias_[2 * i]);
      right =
          gain_noise_[2 * i + 1].normal(1.0, s_.noise.actuation.wheel_gain_sigma) * (right + wheel_bias_[2 * i + 1]);
    }
    // The one clip, at the motor's wheel_speed_max_radps: of the noisy command, so a wheel that
    // the noise pushes over the limit is clipped and counted like any other.
    const robots::WheelSpeedCommand sat = world_.robot(i).command_wheel_speeds(left, right);
    counters_.clipped_wheels += (sat.left_clipped ? 1 : 0) + (sat.right_clipped ? 1 : 0);
    counters_.wheel_commands += 2;
    saturated_[i] = sat.clipped() ? 1 : 0;
    tick_over = tick_over || sat.clipped();
  }
  counters_.wheel_over_limit_steps += tick_over ? 1 : 0;
}

void PhysicsRun::step_physics() {
  for (int k = 0; k < substeps_; ++k) {
    world_.step();
    for (const robots::ChassisPush& p : world_.take_applied_pushes()) {
      events_.push_back({p.t_s, "push", push_detail(p)});
      pushes_applied_.push_back(p);
    }
    now_.clear();
    for (const robots::ContactEvent& c : world_.contacts()) {
      const ContactKey key = key_of(c);
      now_.insert(key);
      counters_.max_penetration_m = std::max(counters_.max_penetration_m, c.max_penetration_m);
      if (active_.count(key)) continue;
      const double tc = world_.time_s();
      if (c.kind == robots::PairKind::RobotRobot) {
        ++counters_.contacts_robot_robot;
        events_.push_back({tc, "contact_robot_robot",
                           "robots " + std::to_string(c.robot_a + 1) + " and " + std::to_string(c.robot_b + 1)});
      } else {
        ++counters_.contacts_robot_obstacle;
        events_.push_back(
            {tc, "contact_robot_obstacle", "robot " + std::to_string(c.robot_a + 1) + " / " + c.obstacle_name});
      }
    }
    std::swap(active_, now_);
  }
  // Slip: rim speed against ground speed, per wheel, once per tick.
  counters_.slip_tick_max_mps = 0.0;
  for (std::size_t i = 0; i < n_; ++i) {
    const robots::RobotState st = world_.robot(i).state();
    for (const robots::WheelState* w : {&st.left, &st.right}) {
      const double slip = std::abs(w->slip_speed_mps());
      counters_.slip_sum_mps += slip;
      counters_.slip_max_mps = std::max(counters_.slip_max_mps, slip);
      counters_.slip_tick_max_mps = std::max(counters_.slip_tick_max_mps, slip);
      ++counters_.slip_samples;
    }
    slip_monitor_.sample(i, st);
  }
}

RunTick PhysicsRun::tick_view(bool last) const {
  return RunTick{RunMode::Physics,    tick_, t_,      last,    p_true_,   theta_true_, axle_, observed_positions(),
                 observed_headings(), &cmd_, &state_, &world_, &counters_};
}

void PhysicsRun::advance(std::span<const controller::WheelSpeeds> wheels) {
  if (finished_) throw std::logic_error("PhysicsRun::advance after the final tick");
  if (!sensed_) throw std::logic_error("PhysicsRun::advance before sense_tick");
  if (wheels.size() != n_) throw std::invalid_argument("PhysicsRun::advance: one wheel-speed pair per robot");
  actuate(wheels);
  notify_observers(false);
  end_tick();
  step_physics();
  ++tick_;
}

void PhysicsRun::act_on_command() {
  for (std::size_t i = 0; i < n_; ++i) {
    const auto& body = s_.robots[i].body;
    wheel_cmd_[i] = estimation_ ? estimation_->wheels(i, cmd_.unicycle[i])
                                : controller::wheel_speeds(cmd_.unicycle[i], body.wheel_radius_m, body.axle_length_m);
  }
  advance(wheel_cmd_);  // actuate() copies each pair onto itself
}

void PhysicsRun::write_summary(RunSummary& summary) const {
  const PhysicsCounters& c = counters_;
  PhysicsSummary& p = summary.physics.emplace();
  p.contacts_robot_robot = c.contacts_robot_robot;
  p.contacts_robot_obstacle = c.contacts_robot_obstacle;
  p.max_penetration_m = c.max_penetration_m;
  p.too_close_steps = c.too_close_steps;
  p.outside_arena_steps = c.outside_arena_steps;
  p.wheel_over_limit_steps = c.wheel_over_limit_steps;
  summary.control_ticks = tick_count();
  p.saturation_fraction =
      c.wheel_commands ? static_cast<double>(c.clipped_wheels) / static_cast<double>(c.wheel_commands) : 0.0;
  p.slip_mean_mps = c.slip_samples ? c.slip_sum_mps / static_cast<double>(c.slip_samples) : 0.0;
  p.slip_max_mps = c.slip_max_mps;
  const robots::BodyDistance& m = c.min_body;
  if (std::isfinite(m.distance_m)) {
    p.min_body_distance_m = m.distance_m;
    p.min_body_distance = BodyDistanceAt{
        m.kind == robots::PairKind::RobotRobot, m.robot_a + 1,
        m.kind == robots::PairKind::RobotRobot ? "robot " + std::to_string(m.robot_b + 1) : m.obstacle_name};
  }
  p.physics_dt_s = world_.dt_s();
  p.physics_substeps = substeps_;
  p.solver_iterations = s_.timing.solver_iterations;
  const robots::BodyModel body = world_.config().body_model;
  p.physics_body = body == robots::BodyModel::Multibody ? "multibody"
                   : body == robots::BodyModel::Rigid   ? "rigid"
                                                        : "planar";
  p.robustness = robustness_summary(world_, slip_monitor_, pushes_applied_);
  controller_events_.write_summary(summary);
}

void PhysicsTimeSeriesLog::on_tick(const RunTick& v) {
  if (v.tick > 0) slip_max_ = std::max(slip_max_, v.counters->slip_tick_max_mps);  // the previous tick's step
}

void PhysicsTimeSeriesLog::on_sample(const RunSample& sample) {
  const RunTick& v = *sample.tick;
  const PhysicsCounters& c = *v.counters;
  const WheelTotals wheels{c.clipped_wheels, c.wheel_commands, c.slip_sum_mps, slip_max_, c.slip_samples};
  if (estimation_ != nullptr) {
    estimation_row_.resize(estimation_->log_size());
    estimation_->log_values(v.positions, estimation_row_);
  }
  const TimeSeriesSample row{v.t_s, metrics_.last_V(), &v.command->field, v.state->k, v.command, estimation_row_};
  log_.write_row(row, metrics_, v.positions, &wheels);
  slip_max_ = 0.0;
}

void PhysicsTrajectoryLog::on_sample(const RunSample& sample) {
  const RunTick& v = *sample.tick;
  const controller::ControllerCommand& cmd = *v.command;
  for (std::size_t i = 0; i < v.headings.size(); ++i) {
    const robots::RobotState st = v.world->robot(i).state();
    const robots::WheelSpeedCommand& applied = v.world->robot(i).last_command();
    csv_.add(v.t_s).add(i + 1).add(v.positions[2 * i]).add(v.positions[2 * i + 1]).add(v.headings[i]);
    csv_.add(st.forward_speed_mps).add(st.yaw_rate_radps).add(v.axles[2 * i]).add(v.axles[2 * i + 1]);
    csv_.add(v.measured_positions[2 * i]).add(v.measured_positions[2 * i + 1]).add(v.measured_headings[i]);
    csv_.add(cmd.unicycle[i].v_mps).add(cmd.unicycle[i].omega_radps);
    csv_.add(applied.left_radps).add(applied.right_radps).add(st.left.omega_radps).add(st.right.omega_radps);
    csv_.end_row();
  }
}

}  // namespace hybridnav::engine
