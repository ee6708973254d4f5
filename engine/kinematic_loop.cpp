#include "engine/kinematic_loop.hpp"

#include "engine/controller_events.hpp"
#include "engine/ode_integrators.hpp"
#include "engine/run_clock.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>

namespace hybridnav::engine {

std::vector<std::string> kinematic_trajectory_columns() {
  return {"t_s", "robot", "x_m", "y_m", "theta_rad", "v_mps", "omega_radps"};
}

namespace {

// The sorted sample times: multiples of the output period, the snapshot times, the end.
std::vector<double> output_times(const worlds::Scenario& s) {
  std::vector<double> times;
  const double T = s.timing.duration_s;
  const double dt = s.timing.output_period_s;
  const auto count = static_cast<std::size_t>(std::floor(T / dt + 1e-9));
  for (std::size_t i = 0; i <= count; ++i) times.push_back(static_cast<double>(i) * dt);
  for (double t : s.snapshots.times_s) times.push_back(t);
  times.push_back(T);
  std::sort(times.begin(), times.end());
  std::vector<double> unique;
  for (double t : times) {
    if (t > T) continue;
    if (unique.empty() || t - unique.back() > 1e-9) unique.push_back(t);
  }
  return unique;
}

template <class Stepper>
double integrate(const worlds::Scenario& s, const ControllerSetup& setup, const RunSettings& settings,
                 Stepper& stepper, CsvWriter& traj, std::vector<RunEvent>& events, RunMetrics& metrics,
                 TimeSeriesLog* series) {
  const controller::NavigationModel& m = *setup.model;
  const bool unicycle = s.kinematic.model == worlds::KinematicSpec::Model::Unicycle;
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
      throw RunAborted("Zeno behaviour: k jumped 100 times at t = " + format_number(t) +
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
  auto write_rows = [&](double t, std::span<const double> x) {
    const controller::FieldEvaluation e = controller::evaluate_field(m, x.first(n), state.k, ws.field);
    if (unicycle) controller::scale_to_unicycle(m, setup.scaling, e, ws.field.f_hat, x.subspan(n, N), cmd);
    else controller::field_velocity(e, ws.field, fbuf);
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
    }
    if (series != nullptr) series->write_row({t, e.V, &e, state.k, nullptr}, metrics, x.first(n));
    prev_t = t;
    first_row = false;
  };

  const std::vector<double> times = output_times(s);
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
        throw RunAborted("integration step size underflow at t = " + format_number(t) +
                         " s: the field is singular or too stiff here");
      }
      continue;
    }
    h = h_try;
    const double t0 = stepper.step_start();
    const double hl = stepper.last_step();
    const double t1 = stepper.t();
    // One evaluation at the step's end serves the jump test and the stall check.
    const controller::FieldEvaluation end_eval = controller::evaluate_field(m, stepper.state().first(n), state.k, ws.field);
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
          if (in_d(zi)) hi = mid; else lo = mid;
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
    if (!finite) throw RunAborted("the state became non-finite at t = " + format_number(seg_end));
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


// Any controller at the control period: the command is held for one period (zero-order hold)
// and the motion over the period is integrated exactly (points move straight; unicycles move on
// arcs of constant v and w, their P ahead of the axle).
double run_sampled(const worlds::Scenario& s, const ControllerSetup& setup, const RunSettings& settings,
                   CsvWriter& traj, std::vector<RunEvent>& events, RunMetrics& metrics, RunSummary& summary,
                   TimeSeriesLog* series) {
  const controller::Controller& c = *setup.controller;
  const controller::NavigationModel& m = c.model();
  const bool unicycle = s.kinematic.model == worlds::KinematicSpec::Model::Unicycle;
  const std::size_t N = m.n_agents;
  const double period = s.timing.control_period_s;
  const auto ticks = static_cast<std::uint64_t>(std::ceil(s.timing.duration_s / period - 1e-9));
  const auto out_every =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(s.timing.output_period_s / period)));
  std::set<std::uint64_t> snapshot_ticks;
  for (double ts : s.snapshots.times_s) {
    const auto k = static_cast<std::uint64_t>(std::floor(ts / period + 1e-9));
    snapshot_ticks.insert(std::min(k, ticks));
    snapshot_ticks.insert(std::min(k + 1, ticks));
  }

  controller::ControllerState state = c.initial_state();
  const std::unique_ptr<controller::ControllerScratch> scratch = c.make_scratch();
  controller::ControllerCommand cmd = c.make_command();
  ControllerEvents tracker(c);
  std::vector<double> x = initial_positions(s);
  std::vector<double> theta = initial_headings(s);
  std::vector<double> heading_out = theta;  // points: the direction of travel
  RunClock clock(settings);
  double t = 0.0;
  for (std::uint64_t tick = 0;; ++tick) {
    t = static_cast<double>(tick) * period;
    clock.check(t, static_cast<double>(ticks) * period, metrics.last_V(), state.jump_count);
    metrics.observe(t, x, events);
    const bool last = tick == ticks;
    if (!last) {
      // Points have no heading: (26) is evaluated at the direction of travel of the last period.
      const std::vector<double>& seen = unicycle ? theta : heading_out;
      c.step(state, controller::ControllerObservation{t, x, seen}, state, cmd, *scratch);
      for (double v : cmd.u) {
        if (!std::isfinite(v)) {
          throw RunAborted("the " + std::string(controller::to_string(c.type())) +
                           " controller returned a non-finite velocity at t = " + format_number(t) + " s");
        }
      }
      tracker.record(t, cmd, state, metrics, events);
    }
    if (tick % out_every == 0 || last || snapshot_ticks.count(tick)) {
      for (std::size_t i = 0; i < N; ++i) {
        const double th = unicycle ? theta[i] : heading_out[i];
        const double v = unicycle ? cmd.unicycle[i].v_mps : std::hypot(cmd.u[2 * i], cmd.u[2 * i + 1]);
        const double w = unicycle ? cmd.unicycle[i].omega_radps : 0.0;
        traj.add(t).add(i + 1).add(x[2 * i]).add(x[2 * i + 1]).add(th).add(v).add(w);
        traj.end_row();
      }
      if (series != nullptr) series->write_row({t, metrics.last_V(), &cmd.field, state.k, &cmd}, metrics, x);
    }
    if (last) break;
    for (std::size_t i = 0; i < N; ++i) {
      if (!unicycle) {
        const double ux = cmd.u[2 * i], uy = cmd.u[2 * i + 1];
        x[2 * i] += ux * period;
        x[2 * i + 1] += uy * period;
        if (ux != 0.0 || uy != 0.0) heading_out[i] = std::atan2(uy, ux);
        continue;
      }
      // Exact arc of the axle under constant (v, w); P is L ahead of it.
      const double L = s.robots[i].lookahead_m;
      const double v = cmd.unicycle[i].v_mps, w = cmd.unicycle[i].omega_radps;
      const double th0 = theta[i], th1 = th0 + w * period;
      double ax = x[2 * i] - L * std::cos(th0), ay = x[2 * i + 1] - L * std::sin(th0);
      if (std::abs(w * period) < 1e-9) {
        ax += v * period * std::cos(0.5 * (th0 + th1));
        ay += v * period * std::sin(0.5 * (th0 + th1));
      } else {
        ax += v / w * (std::sin(th1) - std::sin(th0));
        ay -= v / w * (std::cos(th1) - std::cos(th0));
      }
      theta[i] = th1;
      x[2 * i] = ax + L * std::cos(th1);
      x[2 * i + 1] = ay + L * std::sin(th1);
    }
  }
  clock.finish();
  tracker.write_summary(summary);
  summary.kinematic_integrator = "sampled";
  summary.control_ticks = ticks;
  return t;
}

}  // namespace

bool kinematic_loop_is_sampled(const worlds::Scenario& s, const ControllerSetup& setup) {
  return s.kinematic.integrator == worlds::KinematicSpec::Integrator::Sampled ||
         setup.controller->type() != controller::ControllerType::Hybrid;
}

double run_kinematic_loop(const worlds::Scenario& s, const ControllerSetup& setup, const RunSettings& settings,
                          CsvWriter& traj, std::vector<RunEvent>& events, RunMetrics& metrics,
                          RunSummary& summary, TimeSeriesLog* series) {
  if (kinematic_loop_is_sampled(s, setup)) return run_sampled(s, setup, settings, traj, events, metrics, summary, series);
  const bool unicycle = s.kinematic.model == worlds::KinematicSpec::Model::Unicycle;
  const std::size_t dim = setup.model->n + (unicycle ? setup.model->n_agents : 0);
  if (s.kinematic.integrator == worlds::KinematicSpec::Integrator::Adaptive) {
    DormandPrince54 stepper(dim, s.kinematic.rel_tol, s.kinematic.abs_tol, s.kinematic.max_step_s);
    return integrate(s, setup, settings, stepper, traj, events, metrics, series);
  }
  FixedStepRk4 stepper(dim, s.kinematic.fixed_step_s);
  return integrate(s, setup, settings, stepper, traj, events, metrics, series);
}

}  // namespace hybridnav::engine
