// Cost of one control tick: controller_step = f(x, k), l, rho, the jump test (and a jump when in
// D), (26) and the uniform scaling. N = 3 and 4 are the paper's Examples 2 and 1; larger N are
// robots on a grid, each patrolling its own circle. Also reports heap allocations per tick.
// BM_ControllerTick/T/N: one whole tick of controller T (0 hybrid, 1 barrier certificates, 2 ORCA)
// through the Controller interface (field, nominal, safety filter, (26), scaling) for N robots on
// a grid 0.4 m apart, each patrolling its own circle (pairs near the safety distance).
// BM_LocalBarrierTick/N: one controller_step with controller.barrier: local (margin 0.4 m) for N
// robots on a grid 0.5 m apart (pair threshold 0.3 m: each robot's 4 grid neighbours are near
// pairs), each patrolling its own circle; the near pairs come from the uniform grid.
// BM_LocalBarrierGroupTick/N: the same with b per robot group (the patrol yield) and the swirl.
// BM_Orca: one orca_velocities call for N robots mid-way through an antipodal swap on a circle.
//
// BM_BarrierCertificate: one solve of the single-integrator barrier-certificate QP for N robots
// in the middle of an antipodal swap: N robots start on a circle (spacing 0.35 m, radius at least
// 0.8 m, positions jittered by up to 1 cm) and drive to the opposite point with
// u_nom = clamp(goal - x) certified each 0.033 s tick; the benchmarked state is the one reached
// when an unobstructed robot would be at the centre (the crowd), with that tick's nominal.
//
//   build/bench/bench_controller

#include "allocation_counter.hpp"
#include "controller/barrier_certificate.hpp"
#include "controller/baseline_controllers.hpp"
#include "controller/controller_step.hpp"
#include "controller/orca.hpp"
#include "controller/pose_filter.hpp"
#include "controller/wheel_calibration.hpp"
#include "navigation_test_problems.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

using namespace hybridnav;
using namespace hybridnav::controller;

namespace {

NavigationProblem problem_for(int n) {
  if (n == 3) return test::example2_problem(true);
  if (n == 4) return test::example1_problem();
  return test::grid_problem(static_cast<std::size_t>(n));
}

// Times controller c's tick from x0 (the first robot drifting, so nothing is cached) and sets
// the counters robots and allocs_per_tick; returns the last command.
ControllerCommand time_ticks(benchmark::State& state, const Controller& c, const std::vector<double>& x0) {
  const std::size_t n = x0.size() / 2;
  ControllerState s = c.initial_state();
  ControllerCommand cmd = c.make_command();
  const auto scratch = c.make_scratch();
  const std::vector<double> headings(n, 0.2);
  std::vector<double> x = x0;
  double t = 1.0;
  std::size_t allocations = 0;
  std::int64_t ticks = 0;
  for (auto _ : state) {
    x[0] += 1e-7;
    t += 0.033;
    test::start_counting_allocations();
    c.step(s, {t, x, headings}, s, cmd, *scratch);
    allocations += test::stop_counting_allocations();
    benchmark::DoNotOptimize(cmd.u.data());
    ++ticks;
  }
  state.counters["robots"] = static_cast<double>(n);
  state.counters["allocs_per_tick"] = ticks ? static_cast<double>(allocations) / static_cast<double>(ticks) : 0.0;
  return cmd;
}

void BM_ControlTick(benchmark::State& state) {
  const NavigationProblem p = problem_for(static_cast<int>(state.range(0)));
  const auto m = std::make_shared<const NavigationModel>(test::compile(p));
  time_ticks(state, HybridController(m, CommandScaling{}), p.initial_state);
  state.counters["barrier_factors"] = static_cast<double>(m->factor_count());
}

void BM_LocalBarrierTick(benchmark::State& state) {
  NavigationProblem p = test::grid_problem(static_cast<std::size_t>(state.range(0)), 0.5);
  p.hybrid.barrier = BarrierKind::Local;
  p.hybrid.local_barrier.margin_m = 0.4;
  const auto m = std::make_shared<const NavigationModel>(test::compile(p));
  const ControllerCommand cmd = time_ticks(state, HybridController(m, CommandScaling{}), p.initial_state);
  state.counters["log_b"] = cmd.field.log_b;
}

// The same with b per robot group (each robot its own group): the patrol yield's second pass over
// the near pairs, and the swirl (kappa = 1) in the collision term.
void BM_LocalBarrierGroupTick(benchmark::State& state) {
  NavigationProblem p = test::grid_problem(static_cast<std::size_t>(state.range(0)), 0.5);
  p.hybrid.barrier = BarrierKind::Local;
  p.hybrid.local_barrier.margin_m = 0.4;
  p.hybrid.local_barrier.swirl = 1.0;
  NavigationModel model = test::compile(p);
  model.grouped_barrier = true;
  const auto m = std::make_shared<const NavigationModel>(std::move(model));
  const ControllerCommand cmd = time_ticks(state, HybridController(m, CommandScaling{}), p.initial_state);
  state.counters["log_b"] = cmd.field.log_b;
}

std::shared_ptr<const Controller> controller_of(int type, std::shared_ptr<const NavigationModel> m) {
  BaselineSettings b;
  if (type == 1)
    return std::make_shared<const BarrierCertificateController>(m, CommandScaling{}, b, BarrierCertificateSettings{});
  if (type == 2) {
    return std::make_shared<const OrcaController>(m, CommandScaling{}, b, OrcaSettings{}, 0.033);
  }
  return std::make_shared<const HybridController>(m, CommandScaling{});
}

void BM_ControllerTick(benchmark::State& state) {
  const NavigationProblem p = test::grid_problem(static_cast<std::size_t>(state.range(1)), 0.4);
  const auto c =
      controller_of(static_cast<int>(state.range(0)), std::make_shared<const NavigationModel>(test::compile(p)));
  const ControllerCommand cmd = time_ticks(state, *c, p.initial_state);
  state.SetLabel(std::string(to_string(c->type())));
  state.counters["active"] = static_cast<double>(cmd.active_constraints);
}

// The mid-swap state of N robots (see the top of the file): positions and the nominal there.
struct SwapSnapshot {
  std::vector<double> x, u_nom;
  double radius_m{0.0};
};

SwapSnapshot swap_snapshot(std::size_t n, const BarrierCertificateSettings& settings) {
  constexpr double kPeriod = 0.033;
  SwapSnapshot snap;
  snap.radius_m = std::max(0.8, 0.35 * static_cast<double>(n) / (2.0 * std::numbers::pi));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
  std::vector<double> goal(2 * n), u(2 * n);
  snap.x.resize(2 * n);
  snap.u_nom.resize(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    snap.x[2 * i] = snap.radius_m * std::cos(a) + jitter(rng);
    snap.x[2 * i + 1] = snap.radius_m * std::sin(a) + jitter(rng);
    goal[2 * i] = -snap.radius_m * std::cos(a);
    goal[2 * i + 1] = -snap.radius_m * std::sin(a);
  }
  BarrierCertificateWorkspace ws(n, 0);
  const double t_mid = snap.radius_m / speed_face_offset(settings);
  for (double t = 0.0;; t += kPeriod) {
    for (std::size_t k = 0; k < 2 * n; ++k) snap.u_nom[k] = goal[k] - snap.x[k];
    clamp_to_speed_limit(settings, snap.u_nom);
    if (t >= t_mid) break;
    barrier_certificate(settings, snap.x, snap.u_nom, {}, {}, ws, u);
    for (std::size_t k = 0; k < 2 * n; ++k) snap.x[k] += u[k] * kPeriod;
  }
  return snap;
}

void BM_BarrierCertificate(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  const BarrierCertificateSettings settings;
  const SwapSnapshot snap = swap_snapshot(n, settings);
  BarrierCertificateWorkspace ws(n, 0);
  std::vector<double> u(2 * n);
  std::size_t allocations = 0;
  std::int64_t calls = 0;
  BarrierCertificateResult r;
  for (auto _ : state) {
    test::start_counting_allocations();
    r = barrier_certificate(settings, snap.x, snap.u_nom, {}, {}, ws, u);
    allocations += test::stop_counting_allocations();
    benchmark::DoNotOptimize(u.data());
    ++calls;
  }
  if (r.status != QpStatus::Solved) state.SkipWithError(to_string(r.status));
  state.counters["robots"] = static_cast<double>(n);
  state.counters["rows"] = static_cast<double>(barrier_constraint_count(n, 0));
  state.counters["candidate_rows"] = static_cast<double>(r.candidate_rows);
  state.counters["active"] = static_cast<double>(r.active_constraints);
  state.counters["iterations"] = r.iterations;
  state.counters["allocs_per_call"] = calls ? static_cast<double>(allocations) / static_cast<double>(calls) : 0.0;
}

// N robots of radius 0.08 m on a circle (0.8 m, or wider so that neighbours start 0.4 m apart)
// swapping antipodal positions inside a circular arena 0.5 m wider (one obstacle,
// s = R^2 - x^2 - y^2). Preferred: clamp to v_max of (goal - x), turned clockwise by 0.05 rad
// (the keep-right convention of the tests: the exactly symmetric swap jams). Advanced in pure
// math (x += v T, T = 33 ms) for circle / v_max seconds: the robots crowd around the centre.
struct OrcaScene {
  std::vector<double> x, v, goals, radii, pref, values, gradients, out;
  double arena_m{0.0};
  void update_inputs(double v_max) {
    const std::size_t n = radii.size();
    const double c = std::cos(0.05), s = std::sin(0.05);
    for (std::size_t i = 0; i < n; ++i) {
      double px = goals[2 * i] - x[2 * i], py = goals[2 * i + 1] - x[2 * i + 1];
      const double m = std::hypot(px, py);
      if (m > v_max) {
        px *= v_max / m;
        py *= v_max / m;
      }
      pref[2 * i] = c * px + s * py;
      pref[2 * i + 1] = -s * px + c * py;
      values[i] = arena_m * arena_m - x[2 * i] * x[2 * i] - x[2 * i + 1] * x[2 * i + 1];
      gradients[2 * i] = -2.0 * x[2 * i];
      gradients[2 * i + 1] = -2.0 * x[2 * i + 1];
    }
  }
};

OrcaScene orca_midway_swap(std::size_t n, const OrcaLpSettings& settings, OrcaWorkspace& ws, double period_s) {
  constexpr double kPi = 3.14159265358979323846;
  const double circle = std::max(0.8, 0.4 * static_cast<double>(n) / (2 * kPi));
  OrcaScene sc;
  sc.arena_m = circle + 0.5;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2 * kPi * static_cast<double>(i) / static_cast<double>(n);
    sc.x.insert(sc.x.end(), {circle * std::cos(a), circle * std::sin(a)});
    sc.goals.insert(sc.goals.end(), {-circle * std::cos(a), -circle * std::sin(a)});
    sc.radii.push_back(0.08);
  }
  sc.v.assign(2 * n, 0.0);
  sc.pref.assign(2 * n, 0.0);
  sc.out.assign(2 * n, 0.0);
  sc.values.assign(n, 0.0);
  sc.gradients.assign(2 * n, 0.0);
  for (double t = 0.0; t < circle / settings.max_speed_mps; t += period_s) {
    sc.update_inputs(settings.max_speed_mps);
    orca_velocities(settings, sc.x, sc.radii, sc.v, sc.pref, sc.values, sc.gradients, period_s, ws, sc.out);
    for (std::size_t k = 0; k < 2 * n; ++k) sc.x[k] += sc.out[k] * period_s;
    sc.v = sc.out;
  }
  sc.update_inputs(settings.max_speed_mps);
  return sc;
}

void BM_Orca(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const OrcaLpSettings settings;  // tau 2 s, tau_obst 2 s, neighbours within 1 m, v_max 0.2 m/s
  const double period = 0.033;
  OrcaWorkspace ws(n, 1);
  OrcaScene sc = orca_midway_swap(n, settings, ws, period);
  std::size_t allocations = 0, lines = 0, fallbacks = 0;
  std::int64_t calls = 0;
  for (auto _ : state) {
    sc.x[0] += 1e-7;  // a moving state, so nothing is trivially cached
    test::start_counting_allocations();
    const OrcaResult r =
        orca_velocities(settings, sc.x, sc.radii, sc.v, sc.pref, sc.values, sc.gradients, period, ws, sc.out);
    allocations += test::stop_counting_allocations();
    benchmark::DoNotOptimize(sc.out.data());
    lines += r.lines_total;
    fallbacks += r.infeasible_robots;
    ++calls;
  }
  const double c = calls ? static_cast<double>(calls) : 1.0;
  state.counters["robots"] = static_cast<double>(n);
  state.counters["lines_per_robot"] = static_cast<double>(lines) / c / static_cast<double>(n);
  state.counters["fallback_robots"] = static_cast<double>(fallbacks) / c;
  state.counters["allocs_per_call"] = static_cast<double>(allocations) / c;
}

}  // namespace

// One robot's estimation per tick: the pose filter's update (delay 0 or 3 ticks: the prediction
// through the commands since), the calibration's update and estimate, the corrected wheel command
// led against the body's lag and recording its response, on a robot patrolling under 10 mm of noise.
void BM_EstimationTick(benchmark::State& state) {
  using namespace hybridnav::controller;
  const int delay = static_cast<int>(state.range(0));
  PoseFilterModel fm;
  fm.delay_ticks = delay;
  WheelCalibrationModel cm;
  cm.delay_ticks = delay;
  cm.nominal = {0.016, 0.016, 0.105, 0.0, 0.028, 0.017};  // the engine's starting lags (scenario defaults)
  // The measured path (precomputed: the loop times the estimation only): a patrol of varying
  // curvature on wheels 5 % off, with a deterministic jitter of about +-1 cm.
  const DriveGeometry truth{0.0168, 0.0152, 0.11};
  std::vector<PointPose> measured;
  std::vector<UnicycleCommand> commands;
  PointPose p{};
  std::uint64_t seed = 12345;
  const auto jitter = [&seed] {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return (static_cast<double>(seed >> 11) * 0x1.0p-53 - 0.5) * 0.035;
  };
  for (int k = 0; k < 20000; ++k) {
    measured.push_back({p.x_m + jitter(), p.y_m + jitter(), p.theta_rad});
    commands.push_back({0.1, 0.3 + 0.4 * std::sin(0.011 * k)});
    p = advance_point_pose(p, drive_motion(wheel_speeds(commands.back(), 0.016, 0.105), truth), fm.lookahead_m,
                           fm.period_s);
  }
  PoseFilterState f = make_pose_filter_state(fm, measured[0]);
  WheelCalibrationState c = make_wheel_calibration_state(cm);
  std::uint64_t k = 0;
  WheelSpeeds realized{};
  for (auto _ : state) {
    const std::uint64_t mt = k > static_cast<std::uint64_t>(delay) ? k - static_cast<std::uint64_t>(delay) : 0;
    const PointPose& z = measured[mt % measured.size()];
    wheel_calibration_update(cm, c, mt, z);
    const DriveGeometry g = calibration_estimate(cm, c);
    pose_filter_update(fm, g, f, k, mt, z);
    // As engine/state_estimation: the corrected command led against the lag, then the lag's response recorded.
    const WheelSpeeds wanted =
        corrected_wheel_speeds(slip_compensated(commands[k % commands.size()], g, cm.lookahead_m), g, 12.5);
    const WheelResponseFactors lag = wheel_response_factors(g, cm.period_s);
    const WheelSpeeds w = within_wheel_limit(wheel_lead(realized, wanted, lag), 12.5);
    const RealizedWheels r = wheel_response(realized, clip_wheels(w, 12.5), lag);
    realized = r.end;
    pose_filter_record_command(f, k, r.mean);
    wheel_calibration_record_command(c, k, CalibrationWheels{r.mean, r.end});
    benchmark::DoNotOptimize(f.estimate);
    benchmark::DoNotOptimize(w);
    ++k;
  }
}

BENCHMARK(BM_EstimationTick)->Arg(0)->Arg(3)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_ControllerTick)->ArgsProduct({{0, 1, 2}, {3, 20, 50, 100}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BarrierCertificate)->Arg(3)->Arg(20)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Orca)->Arg(3)->Arg(20)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LocalBarrierTick)->Arg(10)->Arg(50)->Arg(100)->Arg(500)->Arg(2000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LocalBarrierGroupTick)->Arg(10)->Arg(50)->Arg(100)->Arg(500)->Arg(2000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ControlTick)->Arg(3)->Arg(4)->Arg(10)->Arg(25)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
