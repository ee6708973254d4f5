#include "engine/kinematic_loop.hpp"

#include "controller/robotarium.hpp"
#include "controller/unicycle.hpp"
#include "engine/controller_events.hpp"
#include "engine/ode_integrators.hpp"
#include "engine/run_clock.hpp"
#include "engine/tick_clock.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>

namespace hybridnav::engine {

std::vector<std::string> kinematic_trajectory_columns() {
  return {"t_s", "robot", "x_m", "y_m", "theta_rad", "v_mps", "omega_radps"};
}

namespace {

template <class Stepper>
double integrate(const worlds::Scenario& s, const ControllerSetup& setup, const RunSettings& settings, Stepper& stepper,
                 CsvWriter& traj, std::vector<RunEvent>& events, RunMetrics& metrics, TimeSeriesLog* series) {
  const controller::NavigationModel& m = *setup.model;
  const bool unicycle = s.kinematic.model == worlds::KinematicSettings::Model::Unicycle;
  // kinematic.limit_speed: the points' velocity scaled by one factor to the speed limits.
  const bool limit_points = !unicycle && s.kinematic.limit_speed;
  const std::size_t N = m.n_agents;
  const std::size_t n = m.n;
  const std::size_t dim = unicycle ? n + N : n;
  const double T = s.timing.duration_s;

  controller::ControllerState state = controller::initial_controller_state(m);
  controller::ControllerWorkspace ws(m);
  controller::ControllerCommand cmd = controller::make_command(m);
  std::vector<double> z(dim), zi(dim), fbuf(n);
  const std::vector<double> x0 = initial_positions(s);
  const std::vector<double> th0 = initial_headings(s);
  std::copy(x0.begin(), x0.end(), z.begin());
  if (unicycle) std::copy(th0.begin(), th0.end(), z.begin() + static_cast<std::ptrdiff_t>(n));

  const OdeRhs rhs = [&](double, std::span<const double> x, std::span<double> dx) {
    const controller::FieldEvaluation e = controller::evaluate_field(m, x.first(n), state.k, ws.field);
    if (limit_points) {
      controller::scale_point_velocities(m, setup.scaling, e.f_log_scale, ws.field.f_hat, dx.first(n),
                                         controller::speed_up_cap(setup.scaling, e));
      return;
    }
    if (!unicycle) {
      controller::field_velocity(e, ws.field, dx.first(n));
      return;
    }
    controller::scale_to_unicycle(m, setup.scaling, e, ws.field.f_hat, x.subspan(n, N), cmd);
    std::copy(cmd.u.begin(), cmd.u.end(), dx.begin());
    for (std::size_t i = 0; i < N; ++i) dx[n + i] = cmd.unicycle[i].omega_radps;
  };
  // The fastest robot's speed of P for an evaluation at x: f itself for points, the scaled
  // commands for unicycles (what the robots would do).
  auto max_speed = [&](const controller::FieldEvaluation& e, std::span<const double> x) {
    double speed = 0.0;
    if (unicycle) {
      controller::scale_to_unicycle(m, setup.scaling, e, ws.field.f_hat, x.subspan(n, N), cmd);
      return cmd.max_speed_mps;
    }
    if (limit_points)
      return controller::scale_point_velocities(m, setup.scaling, e.f_log_scale, ws.field.f_hat, fbuf,
                                                controller::speed_up_cap(setup.scaling, e));
    controller::field_velocity(e, ws.field, fbuf);
    for (std::size_t i = 0; i < N; ++i) speed = std::max(speed, std::hypot(fbuf[2 * i], fbuf[2 * i + 1]));
    return speed;
  };
  auto in_d = [&](std::span<const double> x) {
    const controller::FieldEvaluation e = controller::evaluate_field(m, x.first(n), state.k, ws.field);
    return controller::in_jump_set(m, e, state.k);
  };
  double burst_start = -1.0;
  std::size_t burst_jumps = 0;
  bool xi_hint_reported = false;
  auto do_jump = [&](double t, std::span<const double> x) {
    // Zeno guard: with a zero dwell time and an empty Xi the state can stay in D after a jump.
    if (burst_jumps == 0 || t - burst_start > 1e-9 * std::max(1.0, t)) {
      burst_start = t;
      burst_jumps = 0;
    }
    if (++burst_jumps > 100) {
      throw RunAborted("Zeno behaviour: k jumped 100 times at t = " + common::run_file_number(t) +
                       " s without flowing (Xi is empty there); set controller.dwell_time_s > 0");
    }
    const controller::FieldEvaluation e = controller::evaluate_field(m, x.first(n), state.k, ws.field);
    JumpRecord r;
    r.t_s = t;
    r.k_before = state.k;
    r.k_after.resize(state.k.size());
    r.xi_empty = controller::jump_map(m, e, state.k, r.k_after);
    state.k = r.k_after;
    state.last_jump_time_s = t;
    ++state.jump_count;
    metrics.record_jump(r, events);
    if (r.xi_empty && !xi_hint_reported) {
      xi_hint_reported = true;
      events.push_back({t, "hint", xi_empty_hint(m)});
    }
  };

  // Trajectory rows at one time, from the state x there.
  std::vector<double> prev_theta = th0;
  double prev_t = 0.0;
  bool first_row = true;
  std::vector<double> sample_theta(N);
  double t_last = T;  // the last sample time (set below)
  auto write_rows = [&](double t, std::span<const double> x) {
    const controller::FieldEvaluation e = controller::evaluate_field(m, x.first(n), state.k, ws.field);
    if (unicycle)
      controller::scale_to_unicycle(m, setup.scaling, e, ws.field.f_hat, x.subspan(n, N), cmd);
    else if (limit_points) {
      controller::scale_point_velocities(m, setup.scaling, e.f_log_scale, ws.field.f_hat, fbuf,
                                         controller::speed_up_cap(setup.scaling, e));
    } else
      controller::field_velocity(e, ws.field, fbuf);
    for (std::size_t i = 0; i < N; ++i) {
      double theta = 0.0, v = 0.0, w = 0.0;
      if (unicycle) {
        theta = x[n + i];
        v = cmd.unicycle[i].v_mps;
        w = cmd.unicycle[i].omega_radps;
      } else {
        // An ideal point has no heading: report the direction of travel and its rate.
        const double fx = fbuf[2 * i], fy = fbuf[2 * i + 1];
        v = std::hypot(fx, fy);
        theta = v > 0 ? std::atan2(fy, fx) : prev_theta[i];
        if (!first_row) {
          theta = prev_theta[i] + std::remainder(theta - prev_theta[i], 2 * M_PI);
          w = t > prev_t ? (theta - prev_theta[i]) / (t - prev_t) : 0.0;
        }
        prev_theta[i] = theta;
      }
      traj.add(t).add(i + 1).add(x[2 * i]).add(x[2 * i + 1]).add(theta).add(v).add(w);
      traj.end_row();
      sample_theta[i] = theta;
    }
    if (series != nullptr) series->write_row({t, e.V, &e, state.k, nullptr, {}}, metrics, x.first(n));
    if (!settings.observers.empty()) {
      const RunSample sample{RunMode::Kinematic, t, t == t_last, x.first(n), sample_theta, e.V, nullptr};
      for (RunObserver* o : settings.observers) o->on_sample(sample);
    }
    prev_t = t;
    first_row = false;
  };

  const std::vector<double> times = continuous_output_times(s);
  t_last = times.back();
  std::size_t next_out = 0;
  RunClock clock(settings);
  double t = 0.0;
  // D is closed: the initial state may already be in it.
  if (in_d(z)) do_jump(0.0, z);
  metrics.observe(0.0, std::span<const double>(z).first(n), events);
  write_rows(0.0, z);
  next_out = 1;
  stepper.reset(rhs, 0.0, z);
  double h = std::min(s.kinematic.max_step_s, 1e-3);
  bool stall_reported = false;
  std::uint64_t steps = 0;
  while (t < T - 1e-12) {
    clock.check(t, T, metrics.last_V(), state.jump_count);
    if (++steps > 200000000ULL) throw RunAborted("more than 2e8 integration steps");
    double h_try = std::min(h, T - t);
    if (!stepper.try_step(rhs, h_try)) {
      h = h_try;
      if (h < 1e-14 * std::max(1.0, t)) {
        throw RunAborted("integration step size underflow at t = " + common::run_file_number(t) +
                         " s: the field is singular or too stiff here: " +
                         singular_field_text(m, stepper.state().first(n), state.k, ws.field));
      }
      continue;
    }
    h = h_try;
    const double t0 = stepper.step_start();
    const double hl = stepper.last_step();
    const double t1 = stepper.t();
    // One evaluation at the step's end serves the jump test and the stall check.
    const controller::FieldEvaluation end_eval =
        controller::evaluate_field(m, stepper.state().first(n), state.k, ws.field);
    const double end_speed = max_speed(end_eval, stepper.state());
    // Locate a jump inside [max(t0, last jump + dwell), t1].
    double t_jump = -1.0;
    const double t_first = std::max(t0, state.last_jump_time_s + m.hybrid.dwell_time_s);
    if (t_first <= t1 && controller::in_jump_set(m, end_eval, state.k)) {
      stepper.interpolate((t_first - t0) / hl, zi);
      if (in_d(zi)) {
        t_jump = t_first;
      } else {
        double lo = t_first, hi = t1;
        for (int it = 0; it < 80 && hi - lo > 1e-13 * std::max(1.0, hi); ++it) {
          const double mid = 0.5 * (lo + hi);
          stepper.interpolate((mid - t0) / hl, zi);
          if (in_d(zi))
            hi = mid;
          else
            lo = mid;
        }
        t_jump = hi;
      }
    }
    const double seg_end = t_jump >= 0 ? t_jump : t1;
    if (t_jump >= 0) {
      stepper.interpolate((t_jump - t0) / hl, zi);
      z = zi;
    } else {
      std::copy(stepper.state().begin(), stepper.state().end(), z.begin());
    }
    const bool finite = std::all_of(z.begin(), z.end(), [](double v) { return std::isfinite(v); });
    // Observed before the rows of this step, so that the time series' window minima include it
    // (the rows do not depend on the metrics).
    if (finite) metrics.observe(seg_end, std::span<const double>(z).first(n), events);
    while (next_out < times.size() && times[next_out] <= seg_end + 1e-12) {
      stepper.interpolate(std::clamp((times[next_out] - t0) / hl, 0.0, 1.0), zi);
      write_rows(times[next_out], zi);
      ++next_out;
    }
    if (!finite) throw RunAborted("the state became non-finite at t = " + common::run_file_number(seg_end));
    if (!stall_reported && t_jump < 0 && controller::is_stalled(m, end_eval, state.k, end_speed)) {
      stall_reported = true;
      events.push_back({seg_end, "stall", hybrid_stall_message(m, end_eval, state.k, end_speed)});
    }
    t = seg_end;
    if (t_jump >= 0) {
      do_jump(t_jump, z);
      stepper.reset(rhs, t, z);
    }
  }
  clock.finish();
  return t;
}

}  // namespace

SampledKinematicRun::SampledKinematicRun(const worlds::Scenario& s, const ControllerSetup& setup, CsvWriter& traj,
                                         std::vector<RunEvent>& events, RunMetrics& metrics)
    : SteppedRun(RunMode::Kinematic, s, setup, worlds::SensingNoise{}, events, metrics),
      traj_(traj),
      unicycle_(s.kinematic.model == worlds::KinematicSettings::Model::Unicycle),
      robotarium_(unicycle_ && s.kinematic.integrator == worlds::KinematicSettings::Integrator::Robotarium),
      x_(initial_positions(s)),
      theta_(initial_headings(s)),
      heading_out_(theta_) {
  if (robotarium_) {
    axle_.resize(2 * n_);
    for (std::size_t i = 0; i < n_; ++i) {
      const double L = s.robots[i].lookahead_m;
      axle_[2 * i] = x_[2 * i] - L * std::cos(theta_[i]);
      axle_[2 * i + 1] = x_[2 * i + 1] - L * std::sin(theta_[i]);
    }
  }
}

void SampledKinematicRun::measure_true() { metrics_.observe(t_, x_, events_); }

RunTick SampledKinematicRun::tick_view(bool last) const {
  return RunTick{RunMode::Kinematic,  tick_, t_,      last,    x_,     headings(), axle_, observed_positions(),
                 observed_headings(), &cmd_, &state_, nullptr, nullptr};
}

void SampledKinematicRun::set_unicycle_command(std::size_t i, const controller::UnicycleCommand& c) {
  cmd_.unicycle.at(i) = c;
  controller::point_velocity(c, headings()[i], s_.robots[i].lookahead_m, cmd_.u[2 * i], cmd_.u[2 * i + 1]);
}

void SampledKinematicRun::set_velocity_command(std::size_t i, double ux, double uy) {
  cmd_.unicycle.at(i) = controller::feedback_linearize(ux, uy, headings()[i], s_.robots[i].lookahead_m);
  cmd_.u[2 * i] = ux;
  cmd_.u[2 * i + 1] = uy;
}

void SampledKinematicRun::write_rows() {
  if (!clock_.is_output_tick(tick_)) return;
  for (std::size_t i = 0; i < n_; ++i) {
    const double th = unicycle_ ? theta_[i] : heading_out_[i];
    const double v = unicycle_ ? cmd_.unicycle[i].v_mps : std::hypot(cmd_.u[2 * i], cmd_.u[2 * i + 1]);
    const double w = unicycle_ ? cmd_.unicycle[i].omega_radps : 0.0;
    traj_.add(t_).add(i + 1).add(x_[2 * i]).add(x_[2 * i + 1]).add(th).add(v).add(w);
    traj_.end_row();
  }
  if (series_ != nullptr) series_->write_row({t_, metrics_.last_V(), &cmd_.field, state_.k, &cmd_, {}}, metrics_, x_);
}

void SampledKinematicRun::advance() {
  if (finished_) throw std::logic_error("SampledKinematicRun::advance after the final tick");
  if (!sensed_) throw std::logic_error("SampledKinematicRun::advance before sense_tick");
  if (decided_) controller_events_.record(t_, cmd_, state_, metrics_, events_);
  if (robotarium_) {
    // rps thresholds the commands before it logs and applies them.
    for (std::size_t i = 0; i < n_; ++i) {
      cmd_.unicycle[i] = controller::robotarium_threshold(cmd_.unicycle[i]);
      controller::point_velocity(cmd_.unicycle[i], theta_[i], s_.robots[i].lookahead_m, cmd_.u[2 * i],
                                 cmd_.u[2 * i + 1]);
    }
  }
  write_rows();
  notify_observers(false);
  for (std::size_t i = 0; i < n_; ++i) {
    if (robotarium_) {
      const double L = s_.robots[i].lookahead_m;
      controller::robotarium_euler_step(axle_[2 * i], axle_[2 * i + 1], theta_[i], cmd_.unicycle[i], period_);
      x_[2 * i] = axle_[2 * i] + L * std::cos(theta_[i]);
      x_[2 * i + 1] = axle_[2 * i + 1] + L * std::sin(theta_[i]);
      continue;
    }
    if (!unicycle_) {
      const double ux = cmd_.u[2 * i], uy = cmd_.u[2 * i + 1];
      x_[2 * i] += ux * period_;
      x_[2 * i + 1] += uy * period_;
      if (ux != 0.0 || uy != 0.0) heading_out_[i] = std::atan2(uy, ux);
      continue;
    }
    // Exact arc of the axle under constant (v, w); P is L ahead of it.
    const double L = s_.robots[i].lookahead_m;
    const double v = cmd_.unicycle[i].v_mps, w = cmd_.unicycle[i].omega_radps;
    const double th0 = theta_[i], th1 = th0 + w * period_;
    double ax = x_[2 * i] - L * std::cos(th0), ay = x_[2 * i + 1] - L * std::sin(th0);
    if (std::abs(w * period_) < 1e-9) {
      ax += v * period_ * std::cos(0.5 * (th0 + th1));
      ay += v * period_ * std::sin(0.5 * (th0 + th1));
    } else {
      ax += v / w * (std::sin(th1) - std::sin(th0));
      ay -= v / w * (std::cos(th1) - std::cos(th0));
    }
    theta_[i] = th1;
    x_[2 * i] = ax + L * std::cos(th1);
    x_[2 * i + 1] = ay + L * std::sin(th1);
  }
  end_tick();
  ++tick_;
}

void SampledKinematicRun::write_summary(RunSummary& summary) const {
  controller_events_.write_summary(summary);
  summary.kinematic_integrator = robotarium_ ? "robotarium" : "sampled";
  summary.control_ticks = tick_count();
}

void SampledKinematicRun::axle_position(std::size_t i, double& x, double& y) const {
  if (robotarium_) {
    x = axle_.at(2 * i);
    y = axle_.at(2 * i + 1);
    return;
  }
  const double L = s_.robots.at(i).lookahead_m;
  x = x_[2 * i] - L * std::cos(headings()[i]);
  y = x_[2 * i + 1] - L * std::sin(headings()[i]);
}

bool kinematic_loop_is_sampled(const worlds::Scenario& s, const ControllerSetup& setup) {
  return s.kinematic.integrator == worlds::KinematicSettings::Integrator::Sampled ||
         s.kinematic.integrator == worlds::KinematicSettings::Integrator::Robotarium ||
         setup.controller->type() != controller::ControllerType::Hybrid;
}

double run_continuous_kinematic_loop(const worlds::Scenario& s, const ControllerSetup& setup,
                                     const RunSettings& settings, CsvWriter& traj, std::vector<RunEvent>& events,
                                     RunMetrics& metrics, TimeSeriesLog* series) {
  const bool unicycle = s.kinematic.model == worlds::KinematicSettings::Model::Unicycle;
  const std::size_t dim = setup.model->n + (unicycle ? setup.model->n_agents : 0);
  if (s.kinematic.integrator == worlds::KinematicSettings::Integrator::Adaptive) {
    DormandPrince54 stepper(dim, s.kinematic.rel_tol, s.kinematic.abs_tol, s.kinematic.max_step_s);
    return integrate(s, setup, settings, stepper, traj, events, metrics, series);
  }
  FixedStepRk4 stepper(dim, s.kinematic.fixed_step_s);
  return integrate(s, setup, settings, stepper, traj, events, metrics, series);
}

}  // namespace hybridnav::engine
