#include "engine/physics_loop.hpp"

#include "controller/unicycle.hpp"
#include "engine/noise_streams.hpp"
#include "engine/robustness.hpp"
#include "engine/run_clock.hpp"
#include "robots/diff_drive_robot.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

namespace hybridnav::engine {

std::vector<std::string> physics_trajectory_columns() {
  return {"t_s",          "robot",        "x_m",          "y_m",
          "theta_rad",    "v_mps",        "omega_radps",  "axle_x_m",
          "axle_y_m",     "measured_x_m", "measured_y_m", "measured_theta_rad",
          "v_cmd_mps",    "omega_cmd_radps", "wheel_cmd_left_radps", "wheel_cmd_right_radps",
          "wheel_left_radps", "wheel_right_radps"};
}

PhysicsWorldConfig physics_config(const worlds::Scenario& s) {
  PhysicsWorldConfig c;
  c.arena = s.arena;
  c.ground = s.ground;
  for (const auto& o : s.obstacles) c.obstacles.push_back(NamedObstacle{o.name, o.geometry});
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const auto& r = s.robots[i];
    RobotPlacement p;
    p.name = r.name.empty() ? "robot " + std::to_string(i + 1) : r.name;
    p.body = r.body;
    p.axle_pose.x_m = r.initial.x_m - r.lookahead_m * std::cos(r.initial.theta_rad);
    p.axle_pose.y_m = r.initial.y_m - r.lookahead_m * std::sin(r.initial.theta_rad);
    p.axle_pose.theta_rad = r.initial.theta_rad;
    c.robots.push_back(p);
  }
  c.dt_s = s.timing.control_period_s / s.timing.physics_substeps;
  c.solver_iterations = s.timing.solver_iterations;
  c.calibrations = draw_calibration_errors(s);  // robustness: the built bodies' model errors
  return c;
}

namespace {

// The contacts of one step, keyed by (kind, robot, other) for onset detection.
using ContactKey = std::tuple<int, std::size_t, std::size_t>;

ContactKey key_of(const ContactEvent& c) {
  return {static_cast<int>(c.kind), c.robot_a, c.kind == PairKind::RobotRobot ? c.robot_b : c.static_body};
}

}  // namespace

double run_physics_loop(const worlds::Scenario& s, const ControllerSetup& setup, const RunSettings& settings,
                        CsvWriter& traj, std::vector<RunEvent>& events, RunMetrics& metrics, nlohmann::json& extra) {
  const controller::NavigationModel& m = setup.model;
  const std::size_t N = m.n_agents;
  const double period = s.timing.control_period_s;
  const int substeps = s.timing.physics_substeps;
  PhysicsWorld world(physics_config(s));
  // Robustness: pushes on the chassis, the pushes applied, the realized wheel slip.
  schedule_pushes(s, world);
  std::vector<ChassisPush> pushes_applied;
  SlipMonitor slip_monitor(N);

  // Noise streams, one per source, robot and wheel.
  std::vector<GaussianStream> pose_noise, heading_noise, gain_noise;
  std::vector<double> wheel_bias;  // left, right per robot
  for (std::size_t i = 0; i < N; ++i) {
    const std::string r = std::to_string(i + 1);
    pose_noise.emplace_back(stream_seed(s.seed, "pose/" + r));
    heading_noise.emplace_back(stream_seed(s.seed, "heading/" + r));
    for (const char* side : {"left", "right"}) {
      const std::string w = r + "/" + side;
      gain_noise.emplace_back(stream_seed(s.seed, "wheel_gain/" + w));
      GaussianStream bias(stream_seed(s.seed, "wheel_bias/" + w));
      wheel_bias.push_back(bias.normal(0.0, s.noise.wheel_bias_sigma_radps));
    }
  }

  controller::ControllerState state = controller::initial_controller_state(m);
  controller::ControllerWorkspace ws(m);
  controller::ControllerCommand cmd = controller::make_command(m);
  std::vector<double> p_true(2 * N), theta_true(N), axle(2 * N);
  // Measurements of the last delay_ticks + 1 ticks (ring buffer): positions then headings.
  const std::size_t delay = static_cast<std::size_t>(s.noise.delay_ticks);
  std::vector<std::vector<double>> ring(delay + 1, std::vector<double>(3 * N));
  std::size_t ring_head = 0;
  std::vector<double> obs_pos(2 * N), obs_theta(N);
  std::vector<controller::WheelSpeeds> wheel_cmd(N);

  // Whole ticks covering the duration (400 s at 0.033 s: 12122 ticks, to 400.026 s).
  const auto ticks = static_cast<std::uint64_t>(std::ceil(s.timing.duration_s / period - 1e-9));
  const auto out_every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(s.timing.output_period_s / period)));
  std::set<std::uint64_t> snapshot_ticks;
  for (double t : s.snapshots.times_s) {
    const auto k = static_cast<std::uint64_t>(std::floor(t / period + 1e-9));
    snapshot_ticks.insert(std::min(k, ticks));
    snapshot_ticks.insert(std::min(k + 1, ticks));
  }

  std::uint64_t too_close = 0, outside = 0, over_limit = 0, clipped_wheels = 0, wheel_commands = 0;
  std::uint64_t contacts_rr = 0, contacts_ro = 0;
  double slip_sum = 0.0, slip_max = 0.0, max_penetration = 0.0;
  std::uint64_t slip_samples = 0;
  BodyDistance min_body;
  std::set<ContactKey> active, now;
  bool stall_reported = false, measured_collision = false;
  RunClock clock(settings);
  double t = 0.0;

  auto read_true = [&]() {
    for (std::size_t i = 0; i < N; ++i) {
      const worlds::Pose2 a = world.robot(i).pose();
      const double L = s.robots[i].lookahead_m;
      axle[2 * i] = a.x_m;
      axle[2 * i + 1] = a.y_m;
      theta_true[i] = a.theta_rad;
      p_true[2 * i] = a.x_m + L * std::cos(a.theta_rad);
      p_true[2 * i + 1] = a.y_m + L * std::sin(a.theta_rad);
    }
  };

  for (std::uint64_t tick = 0;; ++tick) {
    t = static_cast<double>(tick) * period;
    read_true();
    clock.check(t, static_cast<double>(ticks) * period, metrics.last_V(), state.jump_count);
    metrics.observe(t, p_true, events);
    // Robotarium-style checks on the robots' centres.
    bool close = false;
    for (std::size_t i = 0; i < N && !close; ++i) {
      for (std::size_t j = i + 1; j < N; ++j) {
        const double o = s.metrics.too_close_offset_m;
        const double dx = (axle[2 * i] + o * std::cos(theta_true[i])) - (axle[2 * j] + o * std::cos(theta_true[j]));
        const double dy = (axle[2 * i + 1] + o * std::sin(theta_true[i])) - (axle[2 * j + 1] + o * std::sin(theta_true[j]));
        if (std::hypot(dx, dy) < s.metrics.too_close_m) {
          close = true;
          break;
        }
      }
    }
    too_close += close ? 1 : 0;
    bool out = false;
    for (std::size_t i = 0; i < N; ++i) {
      out = out || axle[2 * i] < s.arena.x_min_m || axle[2 * i] > s.arena.x_max_m || axle[2 * i + 1] < s.arena.y_min_m ||
            axle[2 * i + 1] > s.arena.y_max_m;
    }
    outside += out ? 1 : 0;
    const BodyDistance d = world.min_body_distance();
    if (d.distance_m < min_body.distance_m) min_body = d;

    // Sense: noisy, possibly delayed measurements.
    std::vector<double>& slot = ring[ring_head];
    for (std::size_t i = 0; i < N; ++i) {
      slot[2 * i] = pose_noise[i].normal(p_true[2 * i], s.noise.pose_sigma_m);
      slot[2 * i + 1] = pose_noise[i].normal(p_true[2 * i + 1], s.noise.pose_sigma_m);
      slot[2 * N + i] = heading_noise[i].normal(theta_true[i], s.noise.heading_sigma_rad);
    }
    if (tick == 0) {
      for (auto& r : ring) r = slot;
    }
    const std::vector<double>& measured = ring[(ring_head + 1) % ring.size()];  // delay ticks old
    ring_head = (ring_head + 1) % ring.size();
    std::copy(measured.begin(), measured.begin() + static_cast<std::ptrdiff_t>(2 * N), obs_pos.begin());
    std::copy(measured.begin() + static_cast<std::ptrdiff_t>(2 * N), measured.end(), obs_theta.begin());
    const bool last = tick == ticks;

    if (!last) {
      // Control.
      const controller::ControllerObservation obs{t, obs_pos, obs_theta};
      controller::controller_step(m, setup.scaling, state, obs, state, cmd, ws);
      if (cmd.jumped) {
        metrics.record_jump(JumpRecord{t, cmd.k_before, state.k, cmd.xi_empty}, events);
      }
      if (cmd.stalled && !stall_reported) {
        stall_reported = true;
        events.push_back({t, "stall", stall_message(cmd.field, cmd.max_speed_mps)});
      }
      if (cmd.field.collision != measured_collision) {
        measured_collision = cmd.field.collision;
        if (measured_collision) {
          events.push_back({t, "measured_collision",
                            "the measured state is inside a barrier (" + m.factor_name(cmd.field.collision_factor) +
                                "); the controller pushes out of it"});
        }
      }
      // Actuate: wheel speeds, saturation (counted), wheel noise, motors.
      bool tick_over = false;
      for (std::size_t i = 0; i < N; ++i) {
        const auto& body = s.robots[i].body;
        wheel_cmd[i] = controller::wheel_speeds(cmd.unicycle[i], body.wheel_radius_m, body.axle_length_m);
        const robots::WheelSpeedCommand sat =
            robots::saturate_wheel_speeds(wheel_cmd[i].left_radps, wheel_cmd[i].right_radps, body.wheel_speed_max_radps);
        clipped_wheels += (sat.left_clipped ? 1 : 0) + (sat.right_clipped ? 1 : 0);
        wheel_commands += 2;
        tick_over = tick_over || sat.clipped();
        double left = sat.left_radps;
        double right = sat.right_radps;
        if (s.noise.wheel_gain_sigma > 0 || s.noise.wheel_bias_sigma_radps > 0) {
          left = gain_noise[2 * i].normal(1.0, s.noise.wheel_gain_sigma) * (left + wheel_bias[2 * i]);
          right = gain_noise[2 * i + 1].normal(1.0, s.noise.wheel_gain_sigma) * (right + wheel_bias[2 * i + 1]);
        }
        world.robot(i).command_wheel_speeds(left, right);
      }
      over_limit += tick_over ? 1 : 0;
    }

    // Log.
    if (tick % out_every == 0 || last || snapshot_ticks.count(tick)) {
      for (std::size_t i = 0; i < N; ++i) {
        const robots::RobotState st = world.robot(i).state();
        const robots::WheelSpeedCommand& applied = world.robot(i).last_command();
        traj.add(t).add(i + 1).add(p_true[2 * i]).add(p_true[2 * i + 1]).add(theta_true[i]);
        traj.add(st.forward_speed_mps).add(st.yaw_rate_radps).add(axle[2 * i]).add(axle[2 * i + 1]);
        traj.add(obs_pos[2 * i]).add(obs_pos[2 * i + 1]).add(obs_theta[i]);
        traj.add(cmd.unicycle[i].v_mps).add(cmd.unicycle[i].omega_radps);
        traj.add(applied.left_radps).add(applied.right_radps).add(st.left.omega_radps).add(st.right.omega_radps);
        traj.end_row();
      }
    }
    if (last) break;

    // Step the physics.
    for (int k = 0; k < substeps; ++k) {
      world.step();
      for (const ChassisPush& p : world.take_applied_pushes()) {  // robustness: push events
        events.push_back({p.t_s, "push", push_detail(p)});
        pushes_applied.push_back(p);
      }
      now.clear();
      for (const ContactEvent& c : world.contacts()) {
        const ContactKey key = key_of(c);
        now.insert(key);
        max_penetration = std::max(max_penetration, c.max_penetration_m);
        if (active.count(key)) continue;
        const double tc = world.time_s();
        if (c.kind == PairKind::RobotRobot) {
          ++contacts_rr;
          events.push_back({tc, "contact_robot_robot",
                            "robots " + std::to_string(c.robot_a + 1) + " and " + std::to_string(c.robot_b + 1)});
        } else {
          ++contacts_ro;
          events.push_back({tc, "contact_robot_obstacle", "robot " + std::to_string(c.robot_a + 1) + " / " + c.obstacle_name});
        }
      }
      std::swap(active, now);
    }
    // Slip: rim speed against ground speed, per wheel, once per tick.
    for (std::size_t i = 0; i < N; ++i) {
      const robots::RobotState st = world.robot(i).state();
      for (const robots::WheelState* w : {&st.left, &st.right}) {
        const double slip = std::abs(w->slip_speed_mps());
        slip_sum += slip;
        slip_max = std::max(slip_max, slip);
        ++slip_samples;
      }
    }
    slip_monitor.sample(world);  // robustness: slip ratios
  }
  clock.finish();

  extra["contacts_robot_robot"] = contacts_rr;
  extra["contacts_robot_obstacle"] = contacts_ro;
  extra["max_penetration_m"] = max_penetration;
  extra["too_close_steps"] = too_close;
  extra["outside_arena_steps"] = outside;
  extra["wheel_over_limit_steps"] = over_limit;
  extra["control_ticks"] = ticks;
  extra["saturation_fraction"] = wheel_commands ? static_cast<double>(clipped_wheels) / static_cast<double>(wheel_commands) : 0.0;
  extra["slip_mean_mps"] = slip_samples ? slip_sum / static_cast<double>(slip_samples) : 0.0;
  extra["slip_max_mps"] = slip_max;
  if (std::isfinite(min_body.distance_m)) {
    extra["min_body_distance_m"] = min_body.distance_m;
    extra["min_body_distance"] = {
        {"kind", min_body.kind == PairKind::RobotRobot ? "robot_robot" : "robot_obstacle"},
        {"robot", min_body.robot_a + 1},
        {"other", min_body.kind == PairKind::RobotRobot ? "robot " + std::to_string(min_body.robot_b + 1)
                                                         : min_body.obstacle_name}};
  } else {
    extra["min_body_distance_m"] = nullptr;
  }
  extra["physics_dt_s"] = world.dt_s();
  extra["physics_substeps"] = substeps;
  extra["solver_iterations"] = s.timing.solver_iterations;
  add_robustness_summary(extra, world, slip_monitor, pushes_applied);
  return t;
}

}  // namespace hybridnav::engine
