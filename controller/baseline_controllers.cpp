#include "controller/baseline_controllers.hpp"

#include "controller/controller_step.hpp"
#include "controller/robotarium.hpp"

#include <algorithm>
#include <cmath>

namespace hybridnav::controller {

BaselineScratch::BaselineScratch(const NavigationModel& m)
    : field(m),
      obstacle_values(m.n_agents * m.obstacle_names.size()),
      obstacle_gradients(2 * m.n_agents * m.obstacle_names.size()),
      obstacle_point(m.obstacle_names.size()),
      obstacle_jac(m.obstacles.jacobian_nnz()),
      u_nominal(m.n),
      u_safe(m.n),
      qp(m.n_agents, m.obstacle_names.size()),
      orca(m.n_agents, m.obstacle_names.size()),
      points(m.n),
      walled_values(m.n_agents * (m.obstacle_names.size() + 4)),
      walled_gradients(2 * m.n_agents * (m.obstacle_names.size() + 4)),
      walled_gains(m.obstacle_names.size() + 4, 1.0),
      walled_qp(m.n_agents, m.obstacle_names.size() + 4) {
  for (std::size_t w = m.obstacle_names.size(); w < walled_gains.size(); ++w) walled_gains[w] = 0.4;
}

namespace {

// The nominal of docs/baselines.md into scratch.u_nominal; the field (k(0)) into command.field.
void nominal_velocity(const NavigationModel& m, const CommandScaling& scaling, const BaselineSettings& b,
                      std::span<const double> k0, const ControllerObservation& obs, BaselineScratch& ws,
                      ControllerCommand& cmd) {
  cmd.field = evaluate_field(m, obs.positions, k0, ws.field);
  scale_velocities(m, scaling, std::log(b.task_gain), ws.field.h, obs.headings, cmd);
  std::copy(cmd.u.begin(), cmd.u.end(), ws.u_nominal.begin());
}

// Oriented obstacle values s_w(x_i) and gradients for every robot and obstacle.
void obstacle_data(const NavigationModel& m, std::span<const double> x, BaselineScratch& ws) {
  const std::size_t W = m.obstacle_names.size();
  if (W == 0) return;
  const auto rows = m.obstacles.jacobian_rows();
  const auto cols = m.obstacles.jacobian_cols();
  std::fill(ws.obstacle_gradients.begin(), ws.obstacle_gradients.end(), 0.0);
  for (std::size_t i = 0; i < m.n_agents; ++i) {
    m.obstacles.evaluate(x.subspan(2 * i, 2), ws.obstacle_point, ws.obstacle_jac);
    for (std::size_t w = 0; w < W; ++w)
      ws.obstacle_values[i * W + w] = m.obstacle_sign[i * W + w] * ws.obstacle_point[w];
    for (std::size_t z = 0; z < ws.obstacle_jac.size(); ++z) {
      const std::size_t w = rows[z];
      ws.obstacle_gradients[2 * (i * W + w) + cols[z]] += m.obstacle_sign[i * W + w] * ws.obstacle_jac[z];
    }
  }
}

// The safe velocity u to (v, w), scaled uniformly down to s vmax_i, s wmax_i; cmd.u is then the
// velocity of P those (v, w) give.
void map_to_unicycle(const NavigationModel& m, const CommandScaling& scaling, const BaselineSettings& b,
                     std::span<const double> u, std::span<const double> headings, ControllerCommand& cmd) {
  if (b.mapping == UnicycleMapping::FeedbackLinearization) {
    CommandScaling slow = scaling;
    slow.speed_up = false;
    scale_velocities(m, slow, 0.0, u, headings, cmd);
    return;
  }
  double g = 1.0;
  for (std::size_t i = 0; i < m.n_agents; ++i) {
    UnicycleCommand& uc = cmd.unicycle[i];
    uc = robotarium_si_to_uni(u[2 * i], u[2 * i + 1], headings[i], b.si_to_uni_gain, b.si_to_uni_angular_limit_rad_s);
    const UnicycleLimits& lim = m.unicycle[i];
    if (uc.v_mps != 0.0) g = std::min(g, scaling.fraction * lim.v_max_mps / std::abs(uc.v_mps));
    if (uc.omega_radps != 0.0) g = std::min(g, scaling.fraction * lim.omega_max_radps / std::abs(uc.omega_radps));
  }
  double max_speed = 0.0;
  for (std::size_t i = 0; i < m.n_agents; ++i) {
    UnicycleCommand& uc = cmd.unicycle[i];
    uc.v_mps *= g;
    uc.omega_radps *= g;
    point_velocity(uc, headings[i], m.unicycle[i].lookahead_m, cmd.u[2 * i], cmd.u[2 * i + 1]);
    max_speed = std::max(max_speed, std::hypot(cmd.u[2 * i], cmd.u[2 * i + 1]));
  }
  cmd.log_scale = std::log(g);
  cmd.max_speed_mps = max_speed;
}

void reset_hybrid_fields(ControllerCommand& cmd) {
  cmd.jumped = false;
  cmd.xi_empty = false;
  cmd.active_constraints = 0;
  cmd.fallback_robots = 0;
  cmd.solver_iterations = 0;
}

}  // namespace

std::unique_ptr<ControllerScratch> BaselineController::make_scratch() const {
  return std::make_unique<BaselineScratch>(*model_);
}

void BarrierCertificateController::step_robotarium(const ControllerObservation& obs, ControllerCommand& cmd,
                                                   BaselineScratch& ws) const {
  const NavigationModel& m = *model_;
  const std::size_t N = m.n_agents;
  const std::size_t W = m.obstacle_names.size();
  const std::size_t WB = W + 4;
  const bool unicycle_barrier = settings_.pipeline == BarrierPipeline::RobotariumUnicycle;
  // rps's poses: the axle midpoints.
  for (std::size_t i = 0; i < N; ++i) {
    const double L = m.unicycle[i].lookahead_m, th = obs.headings[i];
    ws.points[2 * i] = obs.positions[2 * i] - L * std::cos(th);
    ws.points[2 * i + 1] = obs.positions[2 * i + 1] - L * std::sin(th);
  }
  // The position controller: task_gain (f_b + g chi(0)) at the poses, clipped per robot.
  cmd.field = evaluate_field(m, ws.points, k0_, ws.field);
  for (std::size_t i = 0; i < N; ++i) {
    double& ux = ws.u_nominal[2 * i];
    double& uy = ws.u_nominal[2 * i + 1];
    ux = baseline_.task_gain * ws.field.h[2 * i];
    uy = baseline_.task_gain * ws.field.h[2 * i + 1];
    const double norm = std::sqrt(ux * ux + uy * uy);
    if (norm > settings_.nominal_limit_mps) {
      ux = settings_.nominal_limit_mps * ux / norm;
      uy = settings_.nominal_limit_mps * uy / norm;
    }
  }
  BarrierCertificateSettings qp = settings_;
  qp.octagon = SpeedOctagon::FacesOnAxes;
  const double d = settings_.projection_distance_m;
  if (unicycle_barrier) {
    // create_uni_barrier_certificate_with_boundary: si_to_uni first, then the barrier on the
    // projected points c + d e(theta) with radius r + 2 d.
    qp.safety_radius_m = settings_.safety_radius_m + 2.0 * d;
    for (std::size_t i = 0; i < N; ++i) {
      const double th = obs.headings[i];
      const UnicycleCommand u = robotarium_si_to_uni(ws.u_nominal[2 * i], ws.u_nominal[2 * i + 1], th,
                                                     baseline_.si_to_uni_gain, baseline_.si_to_uni_angular_limit_rad_s);
      point_velocity(u, th, d, ws.u_nominal[2 * i], ws.u_nominal[2 * i + 1]);
      ws.points[2 * i] += d * std::cos(th);
      ws.points[2 * i + 1] += d * std::sin(th);
    }
  }
  SafetyStatus status = SafetyStatus::Solved;
  if (N < 2) {
    std::copy(ws.u_nominal.begin(), ws.u_nominal.end(), ws.u_safe.begin());  // rps returns dxi as is
  } else {
    obstacle_data(m, ws.points, ws);
    const double margin = settings_.boundary_margin_m.value_or(unicycle_barrier ? 0.0 : 0.1);
    const double half = qp.safety_radius_m / 2.0;
    const double x_min = arena_.x_min_m - margin, x_max = arena_.x_max_m + margin;
    const double y_min = arena_.y_min_m - margin, y_max = arena_.y_max_m + margin;
    for (std::size_t i = 0; i < N; ++i) {
      for (std::size_t w = 0; w < W; ++w) {
        ws.walled_values[i * WB + w] = ws.obstacle_values[i * W + w];
        ws.walled_gradients[2 * (i * WB + w)] = ws.obstacle_gradients[2 * (i * W + w)];
        ws.walled_gradients[2 * (i * WB + w) + 1] = ws.obstacle_gradients[2 * (i * W + w) + 1];
      }
      const double x = ws.points[2 * i], y = ws.points[2 * i + 1];
      // The walls +y, -y, +x, -x as rows grad s . u >= -0.4 gamma s^3.
      const double s[4] = {y_max - half - y, y - y_min - half, x_max - half - x, x - x_min - half};
      const double g[4][2] = {{0.0, -1.0}, {0.0, 1.0}, {-1.0, 0.0}, {1.0, 0.0}};
      for (std::size_t k = 0; k < 4; ++k) {
        const std::size_t row = i * WB + W + k;
        ws.walled_values[row] = s[k];
        ws.walled_gradients[2 * row] = g[k][0];
        ws.walled_gradients[2 * row + 1] = g[k][1];
      }
    }
    const BarrierCertificateResult r = barrier_certificate(
        qp, ws.points, ws.u_nominal, ws.walled_values, ws.walled_gradients, ws.walled_gains, ws.walled_qp, ws.u_safe);
    cmd.active_constraints = r.active_constraints;
    cmd.solver_iterations = static_cast<std::uint32_t>(r.iterations);
    switch (r.status) {
      case QpStatus::Solved:
        break;
      case QpStatus::Infeasible:
        status = SafetyStatus::Infeasible;
        break;
      default:
        status = SafetyStatus::Failed;
        break;
    }
    if (status != SafetyStatus::Solved) std::fill(ws.u_safe.begin(), ws.u_safe.end(), 0.0);  // rps: zero on failure
  }
  cmd.safety = status;
  double max_speed = 0.0;
  for (std::size_t i = 0; i < N; ++i) {
    const double th = obs.headings[i];
    const double ux = ws.u_safe[2 * i], uy = ws.u_safe[2 * i + 1];
    const UnicycleCommand u = unicycle_barrier ? feedback_linearize(ux, uy, th, d)
                                               : robotarium_si_to_uni(ux, uy, th, baseline_.si_to_uni_gain,
                                                                      baseline_.si_to_uni_angular_limit_rad_s);
    cmd.unicycle[i] = robotarium_threshold(u);
    point_velocity(cmd.unicycle[i], th, m.unicycle[i].lookahead_m, cmd.u[2 * i], cmd.u[2 * i + 1]);
    max_speed = std::max(max_speed, std::hypot(cmd.u[2 * i], cmd.u[2 * i + 1]));
  }
  cmd.log_scale = 0.0;
  cmd.max_speed_mps = max_speed;
}

void BarrierCertificateController::step(const ControllerState&, const ControllerObservation& obs, ControllerState&,
                                        ControllerCommand& cmd, ControllerScratch& scratch) const {
  auto& ws = static_cast<BaselineScratch&>(scratch);
  const NavigationModel& m = *model_;
  reset_hybrid_fields(cmd);
  if (settings_.pipeline != BarrierPipeline::Hybridnav) {
    step_robotarium(obs, cmd, ws);
    cmd.stalled = is_stalled(m, cmd.field, k0_, cmd.max_speed_mps);
    return;
  }
  nominal_velocity(m, scaling_, baseline_, k0_, obs, ws, cmd);
  obstacle_data(m, obs.positions, ws);
  const BarrierCertificateResult r = barrier_certificate(settings_, obs.positions, ws.u_nominal, ws.obstacle_values,
                                                         ws.obstacle_gradients, ws.qp, ws.u_safe);
  switch (r.status) {
    case QpStatus::Solved:
      cmd.safety = SafetyStatus::Solved;
      break;
    case QpStatus::Infeasible:
      cmd.safety = SafetyStatus::Infeasible;
      break;
    default:
      cmd.safety = SafetyStatus::Failed;
      break;
  }
  cmd.active_constraints = r.active_constraints;
  cmd.solver_iterations = static_cast<std::uint32_t>(r.iterations);
  map_to_unicycle(m, scaling_, baseline_, ws.u_safe, obs.headings, cmd);
  cmd.stalled = is_stalled(m, cmd.field, k0_, cmd.max_speed_mps);
}

OrcaController::OrcaController(std::shared_ptr<const NavigationModel> model, const CommandScaling& scaling,
                               BaselineSettings baseline, OrcaSettings settings, double period_s)
    : BaselineController(std::move(model), scaling, baseline), settings_(std::move(settings)), period_s_(period_s) {
  settings_.lp.obstacle_margin_m = 0.0;  // the model's obstacle boundaries are those of P already
  radii_m_ = model_->radii_m;
  if (settings_.radius_m) radii_m_.assign(radii_m_.size(), *settings_.radius_m);
}

ControllerState OrcaController::initial_state() const {
  ControllerState s;
  s.velocity.assign(model_->n, 0.0);
  return s;
}

void OrcaController::step(const ControllerState& state, const ControllerObservation& obs, ControllerState& next,
                          ControllerCommand& cmd, ControllerScratch& scratch) const {
  auto& ws = static_cast<BaselineScratch&>(scratch);
  const NavigationModel& m = *model_;
  reset_hybrid_fields(cmd);
  nominal_velocity(m, scaling_, baseline_, k0_, obs, ws, cmd);
  obstacle_data(m, obs.positions, ws);
  auto solve = [&] {
    return orca_velocities(settings_.lp, obs.positions, radii_m_, state.velocity, ws.u_nominal, ws.obstacle_values,
                           ws.obstacle_gradients, period_s_, ws.orca, ws.u_safe);
  };
  OrcaResult r = solve();
  std::size_t bound = 0;
  for (std::size_t i = 0; i < m.n; i += 2) {
    bound += (ws.u_safe[i] != ws.u_nominal[i] || ws.u_safe[i + 1] != ws.u_nominal[i + 1]) ? 1 : 0;
  }
  if (settings_.keep_right_rad != 0.0 && bound > 0) {
    // Keep right: robots whose velocity ORCA had to change prefer the right side, then solve again.
    const double c = std::cos(settings_.keep_right_rad), s = std::sin(settings_.keep_right_rad);
    for (std::size_t i = 0; i < m.n; i += 2) {
      if (ws.u_safe[i] == ws.u_nominal[i] && ws.u_safe[i + 1] == ws.u_nominal[i + 1]) continue;
      const double ux = ws.u_nominal[i], uy = ws.u_nominal[i + 1];
      ws.u_nominal[i] = c * ux + s * uy;  // clockwise
      ws.u_nominal[i + 1] = -s * ux + c * uy;
    }
    r = solve();
  }
  cmd.safety = r.infeasible_robots > 0 ? SafetyStatus::Fallback : SafetyStatus::Solved;
  cmd.fallback_robots = r.infeasible_robots;
  cmd.active_constraints = bound;
  map_to_unicycle(m, scaling_, baseline_, ws.u_safe, obs.headings, cmd);
  if (next.velocity.size() != m.n) next.velocity.assign(m.n, 0.0);
  std::copy(cmd.u.begin(), cmd.u.end(), next.velocity.begin());
  cmd.stalled = is_stalled(m, cmd.field, k0_, cmd.max_speed_mps);
}

}  // namespace hybridnav::controller
