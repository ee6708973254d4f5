// The local barrier (controller.barrier: local): the saturation sigma_delta, its agreement with the
// product barrier where every factor is in sigma's linear range, the grid's near pairs against all
// pairs, the properties that carry over (b > 0 on free space, no factor changes sign, l <= -mu rho
// while flowing) on 100 robots patrolling one circle, zero allocations, and controller.tuning: auto.

#include "controller/auto_tuning.hpp"
#include "controller/controller_step.hpp"
#include "controller/local_barrier.hpp"
#include "navigation_test_problems.hpp"

#include <catch2/catch.hpp>

#include "allocation_counter.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

using namespace hybridnav;
using namespace hybridnav::controller;

namespace {

NavigationModel compile_local(NavigationProblem p, double margin_m = 0.4) {
  p.hybrid.barrier = BarrierKind::Local;
  p.hybrid.local_barrier.margin_m = margin_m;
  return test::compile(p);
}

// N robots patrolling one circle of radius R (0.45 m of arc per robot), each started up to 0.3 m
// inside or outside it near its own angle (jittered), pair threshold 0.2 m, no obstacles. (From
// a square grid, robots that share a direction from the centre head for the same point of the
// circle and, patrolling at equal speeds, one stays queued off it: docs/scaling.md.)
NavigationProblem circle_patrol(std::size_t n, double spacing, std::uint64_t seed) {
  NavigationProblem p;
  p.n_agents = n;
  const double radius = std::max(1.0, spacing * static_cast<double>(n) / (2.0 * std::numbers::pi));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> radial(-0.3, 0.3), angular(-0.01, 0.01);
  for (std::size_t i = 0; i < n; ++i) {
    const std::string s = std::to_string(i + 1);
    p.targets.push_back(test::agents_poly("x" + s + "^2 + y" + s + "^2 - " + std::to_string(radius * radius), n));
    p.target_labels.push_back("robot " + s + " circle");
    const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n) + angular(rng);
    const double r = radius + radial(rng);
    p.initial_state.push_back(r * std::cos(a));
    p.initial_state.push_back(r * std::sin(a));
  }
  p.collision_radii_m.assign(n, 0.1);
  return p;
}

// 8 robots on V (the unit circle of circle_patrol(8, ...)): robots 1 and 2 0.3 m apart (below the
// pair's delta at margin 0.3 m), the others 0.9 m apart and farther than the margin from both.
std::vector<double> two_close_on_unit_circle() {
  std::vector<double> x(16);
  for (std::size_t i = 0; i < 8; ++i) {
    const double a = i == 0 ? 0.0 : i == 1 ? 0.3 : 1.2 + 0.896 * static_cast<double>(i - 2);
    x[2 * i] = std::cos(a);
    x[2 * i + 1] = std::sin(a);
  }
  return x;
}

// circle_patrol(8, ...) with the local barrier (margin 0.3 m) and b per robot group.
NavigationModel grouped_circle8() {
  NavigationModel m = compile_local(circle_patrol(8, 0.45, 5), 0.3);
  m.grouped_barrier = true;
  return m;
}

}  // namespace

TEST_CASE("sigma_delta: S(t) = t near 0, 1 beyond 1, increasing, with S, S', S'' continuous", "[local_barrier]") {
  CHECK(saturation(0.0).value == 0.0);
  CHECK(saturation(0.25).value == 0.25);
  CHECK(saturation(0.25).d1 == 1.0);
  CHECK(saturation(1.0).value == 1.0);
  CHECK(saturation(7.0).value == 1.0);
  CHECK(saturation(7.0).d1 == 0.0);
  for (double knot : {0.5, 1.0}) {
    const double eps = 1e-9;
    const Saturation lo = saturation(knot - eps), hi = saturation(knot + eps);
    CHECK(std::abs(lo.value - hi.value) < 1e-8);
    CHECK(std::abs(lo.d1 - hi.d1) < 1e-7);
    CHECK(std::abs(lo.d2 - hi.d2) < 1e-6);
  }
  // Derivatives against central differences, and monotone on (0, 1).
  double previous = 0.0;
  for (int k = 1; k < 1000; ++k) {
    const double t = k / 1000.0, h = 1e-6;
    const Saturation s = saturation(t);
    CHECK(s.d1 > 0.0);
    CHECK(s.value > previous);
    previous = s.value;
    CHECK(std::abs((saturation(t + h).value - saturation(t - h).value) / (2 * h) - s.d1) < 1e-6);
    CHECK(std::abs((saturation(t + h).d1 - saturation(t - h).d1) / (2 * h) - s.d2) <
          1e-4);  // O(h) at the knots, where S''' jumps
  }
}

TEST_CASE("the local barrier equals the product barrier where every factor is in sigma's linear range",
          "[local_barrier]") {
  // Example 2 (3 robots, 4 walls) with every delta 8: all factors stay below 4 = delta / 2 in the
  // workspace, where sigma(h) = h / delta, so b_local = b_product / 8^F, grad log b is the same,
  // and f_local(gamma1, gamma2) = f_product(gamma1 / D^2, gamma2 D) with D = 8^F.
  NavigationProblem p = test::example2_problem(false);
  const NavigationModel product = test::compile(p);
  p.hybrid.barrier = BarrierKind::Local;
  p.hybrid.local_barrier.pair_delta_m2 = 8.0;
  p.hybrid.local_barrier.obstacle_delta.assign(4, 8.0);
  const NavigationModel local = test::compile(p);
  const double log_d = static_cast<double>(product.factor_count()) * std::log(8.0);
  FieldWorkspace wp(product), wl(local);
  const auto states = test::random_free_states(product, p.initial_state, 0.3, 50, 5);
  for (const auto& x : states) {
    const std::vector<double> k = {2e3, 0.05, 0.7, -0.3, 1.1};
    const std::vector<double> k_product = {k[0] * std::exp(-2 * log_d), k[1] * std::exp(log_d), k[2], k[3], k[4]};
    const FieldEvaluation el = evaluate_field(local, x, k, wl);
    const FieldEvaluation ep = evaluate_field(product, x, k_product, wp);
    CHECK(el.log_b == Approx(ep.log_b - log_d).epsilon(1e-12));
    std::vector<double> fl(local.n), fp(product.n);
    field_velocity(el, wl, fl);
    field_velocity(ep, wp, fp);
    for (std::size_t i = 0; i < local.n; ++i) {
      CHECK(wl.grad_log_b[i] == Approx(wp.grad_log_b[i]).epsilon(1e-12).margin(1e-12));
      CHECK(fl[i] == Approx(fp[i]).epsilon(1e-9).margin(1e-12));
    }
    CHECK(scaled_l(el, k) * std::exp(el.l_log_scale) ==
          Approx(scaled_l(ep, k_product) * std::exp(ep.l_log_scale)).epsilon(1e-9));
  }
}

TEST_CASE("grad log b from the grid's near pairs equals the all-pairs computation (N = 100)", "[local_barrier]") {
  const NavigationProblem p = test::grid_problem(100, 0.4);
  const NavigationModel m = compile_local(p);
  FieldWorkspace ws(m);
  std::vector<double> all(m.n);
  const std::vector<double> k = {1.0, 1.0};
  std::vector<double> kk(m.k_ranges.size(), 1.0);
  const auto states = test::random_free_states(m, p.initial_state, 0.04, 20, 9);
  for (const auto& x : states) {
    const FieldEvaluation e = evaluate_field(m, x, kk, ws);
    const double log_b_all = local_barrier_all_pairs(m, x, all);
    CHECK(e.log_b == Approx(log_b_all).epsilon(1e-13).margin(1e-13));
    double scale = 0.0;
    for (double g : all) scale = std::max(scale, std::abs(g));
    for (std::size_t i = 0; i < m.n; ++i) CHECK(std::abs(ws.grad_log_b[i] - all[i]) <= 1e-13 * scale);
  }
  // A team spread far beyond its interaction distance still finds every near pair (cells grow).
  std::vector<double> x = states.front();
  for (std::size_t i = 0; i < 50; ++i) x[2 * i] += 1e4;
  const FieldEvaluation e = evaluate_field(m, x, kk, ws);
  CHECK(e.log_b == Approx(local_barrier_all_pairs(m, x, all)).epsilon(1e-13).margin(1e-13));
  (void)k;
}

TEST_CASE("the local barrier's b satisfies 0 < b <= 1 and its range does not grow with N", "[local_barrier]") {
  for (std::size_t n : {10u, 50u, 100u}) {
    const NavigationProblem p = test::grid_problem(n, 1.0);
    const NavigationModel m = compile_local(p);
    FieldWorkspace ws(m);
    std::vector<double> k(m.k_ranges.size(), 1.0);
    const FieldEvaluation e = evaluate_field(m, p.initial_state, k, ws);
    CHECK(e.log_b <= 0.0);
    CHECK(e.log_b > -1.0);  // robots 1 m apart: only the walls near the edge of the grid count
  }
}

TEST_CASE("grouped local barrier: groups follow the target rows, l = grad V . f is chi-free, its gamma1 part <= 0",
          "[local_barrier]") {
  // 20 robots on one circle, robots 1 and 2 also held 0.45 m apart: 19 groups.
  NavigationProblem p = circle_patrol(20, 0.45, 7);
  p.targets.push_back(test::agents_poly("(x1 - x2)^2 + (y1 - y2)^2 - 0.2025", p.n_agents));
  p.target_labels.push_back("robots 1 and 2 apart");
  NavigationModel m = compile_local(p, 0.3);
  m.grouped_barrier = true;
  REQUIRE(m.n_groups == 19);
  CHECK(m.robot_group[0] == m.robot_group[1]);
  for (std::size_t i = 2; i < m.n_agents; ++i) CHECK(m.robot_group[i] != m.robot_group[0]);
  FieldWorkspace ws(m);
  // Crowded states (0.5 m jitter): many pairs below delta, so the groups' b_G differ.
  const auto states = test::random_free_states(m, p.initial_state, 0.5, 40, 11);
  std::size_t distinct = 0;
  for (const auto& x : states) {
    std::vector<double> k(m.k_ranges.size(), 0.0);
    k[0] = 0.3;
    k[1] = 0.02;
    double l_first = 0.0;
    for (int trial = 0; trial < 2; ++trial) {
      for (std::size_t c = 2; c < k.size(); ++c) k[c] = trial == 0 ? 0.5 : -1.7 + 0.1 * static_cast<double>(c);
      const FieldEvaluation e = evaluate_field(m, x, k, ws);
      std::vector<double> f(m.n);
      field_velocity(e, ws, f);
      double l_direct = 0.0;
      for (std::size_t q = 0; q < m.n; ++q) l_direct += ws.grad_a[q] * f[q];
      const double l = scaled_l(e, k) * std::exp(e.l_log_scale);
      CHECK(l == Approx(l_direct).epsilon(1e-8).margin(1e-12 * std::abs(e.a1 * k[0]) * std::exp(e.l_log_scale)));
      CHECK(e.a1 <= 0.0);
      if (trial == 0)
        l_first = l;
      else
        CHECK(l == Approx(l_first).epsilon(1e-10));  // chi does not enter l
    }
    const auto [lo, hi] = std::minmax_element(ws.log_b_group.begin(), ws.log_b_group.end());
    distinct += *hi - *lo > 0.1 ? 1 : 0;
  }
  CHECK(distinct > 10);
}

TEST_CASE("patrol yield: 1 while the patrol opens a factor, sigma^2 head-on, C^1 and monotone in between",
          "[local_barrier]") {
  for (double sigma : {0.05, 0.3, 0.7, 0.95}) {
    const double s2 = sigma * sigma;
    CHECK(patrol_yield(sigma, 1.0, 0.0, 1.0, 0.0) == 1.0);          // moving along grad h: opens
    CHECK(patrol_yield(sigma, 1.0, 0.0, 0.0, 2.0) == 1.0);          // tangential (u = 0)
    CHECK(patrol_yield(sigma, 1.0, 0.0, -1.0, 0.0) == Approx(s2));  // head-on
    CHECK(patrol_yield(sigma, 1.0, 0.0, 0.0, 0.0) == Approx(s2));   // no patrol velocity
    CHECK(patrol_yield(1.0, 1.0, 0.0, -1.0, 0.0) == 1.0);           // beyond delta
    // y at approach cosine u: a patrol velocity at angle acos(-u) to grad h = (1, 0).
    const auto y_at = [&](double u) {
      return patrol_yield(sigma, 1.0, 0.0, -u, std::sqrt(std::max(0.0, 1.0 - u * u)));
    };
    double previous = 1.0;
    for (double u = 0.0; u <= 1.0; u += 1e-3) {
      const double y = y_at(u);
      CHECK(y >= s2 - 1e-15);
      CHECK(y <= 1.0);
      CHECK(y <= previous + 1e-15);   // more head-on never yields less
      CHECK(u * y <= sigma + 1e-12);  // the closing rate u y stays within sigma: O(h) near contact
      previous = y;
    }
    // C^1: the one-sided slopes at the ends of the step (u = 0 and u = sigma) vanish like the
    // constant pieces' beside them.
    const double eps = 1e-7 * sigma;
    CHECK(std::abs(y_at(eps) - 1.0) / eps < 1e-4 / (sigma * sigma));
    CHECK(std::abs(y_at(sigma) - y_at(sigma - eps)) / eps < 1e-4 / (sigma * sigma));
    CHECK(y_at(sigma) == Approx(s2));
    CHECK(y_at(0.5 * sigma) == Approx(s2 + 0.5 * (1.0 - s2)));  // the step's midpoint
  }
}

TEST_CASE(
    "b per group: the robot whose patrol closes a near pair yields, the one ahead keeps its speed; Y_G from "
    "the grid equals all pairs",
    "[local_barrier]") {
  const NavigationProblem p = circle_patrol(8, 0.45, 5);
  NavigationModel m = grouped_circle8();
  m.hybrid.chi_scaling = ChiScaling::UnitSpeed;
  FieldWorkspace ws(m);
  const std::vector<double> x = two_close_on_unit_circle();
  std::vector<double> k(m.k_ranges.size(), 1.0);
  const FieldEvaluation e = evaluate_field(m, x, k, ws);
  std::vector<double> f(m.n);
  field_velocity(e, ws, f);
  // The patrol's sense along the circle: robot 1 moves toward robot 2 (ahead) or away from it.
  const double v1x = ws.h[0] - ws.fb[0], v1y = ws.h[1] - ws.fb[1];
  const bool one_closes = (x[2] - x[0]) * v1x + (x[3] - x[1]) * v1y > 0.0;
  const double s1 = std::hypot(f[0], f[1]), s2 = std::hypot(f[2], f[3]), free_speed = std::hypot(f[8], f[9]);
  INFO("speeds " << s1 << " " << s2 << " free " << free_speed);
  REQUIRE(free_speed > 0.0);
  const double behind = one_closes ? s1 : s2, ahead = one_closes ? s2 : s1;
  CHECK(ahead == Approx(free_speed).epsilon(1e-9));  // the robot ahead is not slowed
  CHECK(behind < 0.5 * free_speed);                  // the one behind yields (sigma^2 on its patrol)

  // Y_G against an all-pairs reference on crowded random states.
  const auto states = test::random_free_states(m, p.initial_state, 0.5, 20, 3);
  for (const auto& xs : states) {
    evaluate_field(m, xs, k, ws);
    std::vector<double> ref(m.n_groups, 0.0);
    for (std::size_t i = 0; i < m.n_agents; ++i) {
      for (std::size_t j = i + 1; j < m.n_agents; ++j) {
        const double dx = xs[2 * i] - xs[2 * j], dy = xs[2 * i + 1] - xs[2 * j + 1];
        const double r = m.radii_m[i] + m.radii_m[j];
        const double sigma = saturation((dx * dx + dy * dy - r * r) / pair_delta(m, i, j)).value;
        if (!(sigma < 1.0)) continue;
        ref[m.robot_group[i]] +=
            std::log(patrol_yield(sigma, dx, dy, ws.h[2 * i] - ws.fb[2 * i], ws.h[2 * i + 1] - ws.fb[2 * i + 1]));
        ref[m.robot_group[j]] +=
            std::log(patrol_yield(sigma, -dx, -dy, ws.h[2 * j] - ws.fb[2 * j], ws.h[2 * j + 1] - ws.fb[2 * j + 1]));
      }
    }
    for (std::size_t g = 0; g < m.n_groups; ++g) CHECK(ws.log_yield_group[g] == Approx(ref[g]).margin(1e-12));
  }
}

namespace {

// 100 robots on one circle from near their own angles, tuned as controller.tuning: auto with b of
// the whole team (grouped 0) or per robot group (1), stepped at 33 ms as unicycles (P 0.1 m ahead,
// each (v, w) held over the period) until V < 1e-4 or 600 s.
void circle100_run(int grouped) {
  const NavigationProblem p = circle_patrol(100, 0.45, 3);
  NavigationModel m = compile_local(p, 0.198);
  CommandScaling scaling;
  scaling.speed_up = true;  // velocity_scaling: to_limit, so that the robots near the centre keep moving
  // Parameters as controller.tuning: auto derives them (the defaults' gamma box does not fit).
  TuningInputs in;
  in.check_duration_s = 10.0;
  in.grouped_barrier = grouped;
  const TuningResult tuning = auto_tune(m, check_feasibility(m, p.initial_state, 5), p.initial_state, scaling, in);
  m = tuned_model(m, tuning);
  REQUIRE(m.grouped_barrier == (grouped == 1));
  ControllerWorkspace ws(m);
  ControllerState state = initial_controller_state(m);
  ControllerCommand cmd = make_command(m);
  std::vector<double> x = p.initial_state, headings(m.n_agents, 0.0), factors(m.factor_count());
  barrier_factors(m, x, factors);
  for (double f : factors) REQUIRE(f > 0);
  const double period = 0.033;
  double V = 0.0;
  std::size_t flow_violations = 0, sign_changes = 0;
  double t = 0.0;
  for (; t < 600.0; t += period) {
    controller_step(m, scaling, state, {t, x, headings}, state, cmd, ws);
    REQUIRE(std::isfinite(cmd.field.log_b));
    V = cmd.field.V;
    // After the tick's jump (if any), (x, k) is in the flow set: l <= -mu rho.
    if (V > m.hybrid.jump_v_tolerance && t - state.last_jump_time_s >= m.hybrid.dwell_time_s &&
        in_jump_set(m, cmd.field, state.k)) {
      ++flow_violations;
    }
    // Each robot's unicycle (v, w) held over the period and integrated exactly (arcs), as the
    // sampled kinematic loop does; P sits L ahead of the axle.
    for (std::size_t i = 0; i < m.n_agents; ++i) {
      const double L = m.unicycle[i].lookahead_m, th = headings[i];
      const double v = cmd.unicycle[i].v_mps, w = cmd.unicycle[i].omega_radps, th1 = th + w * period;
      double cx = x[2 * i] - L * std::cos(th), cy = x[2 * i + 1] - L * std::sin(th);
      if (std::abs(w) > 1e-9) {
        cx += v / w * (std::sin(th1) - std::sin(th));
        cy += v / w * (std::cos(th) - std::cos(th1));
      } else {
        cx += v * period * std::cos(th);
        cy += v * period * std::sin(th);
      }
      headings[i] = th1;
      x[2 * i] = cx + L * std::cos(th1);
      x[2 * i + 1] = cy + L * std::sin(th1);
    }
    barrier_factors(m, x, factors);
    for (double f : factors) sign_changes += f > 0 ? 0 : 1;
    if (V < 1e-4) break;
  }
  INFO("grouped " << grouped << ": t = " << t << " s, V = " << V << ", jumps " << state.jump_count);
  CHECK(sign_changes == 0);
  CHECK(flow_violations == 0);
  CHECK(V < 1e-4);
}

}  // namespace

TEST_CASE("local barrier, 100 robots on one circle (kinematic): no sign change, l <= -mu rho, V converges",
          "[local_barrier][slow]") {
  circle100_run(0);
}

TEST_CASE("grouped local barrier, 100 robots on one circle (kinematic): no sign change, l <= -mu rho, V converges",
          "[local_barrier][slow]") {
  circle100_run(1);
}

TEST_CASE("the local barrier's controller step allocates nothing (N = 100)", "[local_barrier][alloc]") {
  const NavigationProblem p = test::grid_problem(100, 0.4);
  const NavigationModel m = compile_local(p);
  ControllerWorkspace ws(m);
  ControllerState s = initial_controller_state(m);
  ControllerCommand cmd = make_command(m);
  const std::vector<double> headings(100, 0.3);
  std::vector<double> x = p.initial_state;
  controller_step(m, CommandScaling{}, s, {0.0, x, headings}, s, cmd, ws);
  test::start_counting_allocations();
  for (int i = 0; i < 20; ++i) {
    x[3] += 1e-4;
    controller_step(m, CommandScaling{}, s, {0.1 * i, x, headings}, s, cmd, ws);
  }
  CHECK(test::stop_counting_allocations() == 0);
}

TEST_CASE("arrive_then_patrol: the unit-speed chi divided by 1 + D / d0^2, with l and V' unchanged", "[chi]") {
  // Two robots on circles of radius 1 about (0, 0) and (5, 0): robot 1 at r = 1.1 (0.1 m out),
  // robot 2 on its circle. Each column of g moves one robot, so D_c is that robot's own
  // p^2 / |grad p|^2 = 0.21^2 / 2.2^2 for robot 1 and 0 for robot 2.
  NavigationProblem p;
  p.n_agents = 2;
  p.targets = {test::agents_poly("x1^2 + y1^2 - 1", 2), test::agents_poly("(x2 - 5)^2 + y2^2 - 1", 2)};
  p.target_labels = {"robot 1 circle", "robot 2 circle"};
  p.initial_state = {1.1, 0.0, 5.0, 1.0};
  p.collision_radii_m = {0.1, 0.1};
  p.hybrid.chi_scaling = ChiScaling::UnitSpeed;
  const NavigationModel unit = test::compile(p);
  p.hybrid.chi_scaling = ChiScaling::ArriveThenPatrol;
  p.hybrid.chi_arrival_distance_m = 0.05;
  const NavigationModel arrive = test::compile(p);
  REQUIRE(unit.h == 2);
  const std::vector<double> x = p.initial_state;
  const std::vector<double> k = unit.initial_k();
  FieldWorkspace wu(unit), wa(arrive);
  const FieldEvaluation eu = evaluate_field(unit, x, k, wu);
  const FieldEvaluation ea = evaluate_field(arrive, x, k, wa);
  // Which column moves which robot: the column with a nonzero entry in robot 1's rows.
  std::size_t col1 = unit.h;
  for (std::size_t z = 0; z < unit.g_row.size(); ++z) {
    if (unit.g_row[z] < 2) col1 = unit.g_col[z];
  }
  REQUIRE(col1 < 2);
  const double D1 = (0.21 * 0.21) / (2.2 * 2.2);
  CHECK(wa.chi_effective[col1] == Approx(wu.chi_effective[col1] / (1.0 + D1 / 0.0025)).epsilon(1e-12));
  CHECK(wa.chi_effective[1 - col1] == Approx(wu.chi_effective[1 - col1]).epsilon(1e-12));
  CHECK(wa.chi_effective[col1] < 0.25 * wu.chi_effective[col1]);  // 0.1 m out: under a quarter speed
  // chi never enters l = grad V . f (J g = 0): the jump test sees the same numbers.
  CHECK(ea.a1 == Approx(eu.a1).epsilon(1e-12));
  CHECK(ea.a2 == Approx(eu.a2).epsilon(1e-12));
  CHECK(ea.rho_scaled == Approx(eu.rho_scaled).epsilon(1e-12));
}

namespace {

// Two robots swapping places head-on (point targets: g has no columns), local barrier with b of
// the team, kappa as given, tuned as tuning: auto derives it; stepped as points at 33 ms for 200 s.
struct SwapOutcome {
  double V{0.0};
  std::size_t sign_changes{0};
  double min_distance{1e9};
};
SwapOutcome head_on_swap(double kappa) {
  NavigationProblem p;
  p.n_agents = 2;
  for (const char* row : {"x1 - 1", "y1", "x2 + 1", "y2"}) p.targets.push_back(test::agents_poly(row, 2));
  p.target_labels = {"x1", "y1", "x2", "y2"};
  p.initial_state = {-1.0, 0.0, 1.0, 0.0};
  p.collision_radii_m = {0.1, 0.1};
  p.hybrid.local_barrier.swirl = kappa;
  NavigationModel m = compile_local(p, 0.2);
  TuningInputs in;
  in.check_duration_s = 5.0;
  in.grouped_barrier = 0;
  m = tuned_model(m, auto_tune(m, check_feasibility(m, p.initial_state, 5), p.initial_state, CommandScaling{}, in));
  ControllerWorkspace ws(m);
  ControllerState state = initial_controller_state(m);
  ControllerCommand cmd = make_command(m);
  std::vector<double> x = p.initial_state, headings(2, 0.0), factors(m.factor_count());
  SwapOutcome out;
  for (double t = 0.0; t < 200.0; t += 0.033) {
    controller_step(m, CommandScaling{}, state, {t, x, headings}, state, cmd, ws);
    out.V = cmd.field.V;
    for (std::size_t q = 0; q < 4; ++q) x[q] += cmd.u[q] * 0.033;
    barrier_factors(m, x, factors);
    for (double f : factors) out.sign_changes += f > 0 ? 0 : 1;
    out.min_distance = std::min(out.min_distance, std::hypot(x[0] - x[2], x[1] - x[3]));
  }
  return out;
}

}  // namespace

TEST_CASE("swirl: robots meeting head-on pass each other; without it they stop facing each other",
          "[local_barrier][swirl]") {
  const SwapOutcome still = head_on_swap(0.0);
  const SwapOutcome swirl = head_on_swap(1.0);
  INFO("kappa 0: V " << still.V << ", kappa 1: V " << swirl.V << ", least distance " << swirl.min_distance);
  CHECK(still.V > 1.0);   // the symmetric deadlock: both stop short of each other on the x axis
  CHECK(swirl.V < 1e-4);  // both arrive
  CHECK(swirl.sign_changes == 0);
  CHECK(swirl.min_distance > 0.2);
}

TEST_CASE("swirl: the turned collision term keeps l = grad V . f and the decrease of r = a / b along it",
          "[local_barrier][swirl]") {
  for (int grouped = 0; grouped < 2; ++grouped) {
    NavigationProblem p = circle_patrol(20, 0.45, 9);
    NavigationModel plain = compile_local(p, 0.3);
    plain.grouped_barrier = grouped == 1;
    NavigationModel turned = plain;
    turned.local_swirl = 1.5;
    FieldWorkspace ws_plain(plain), ws_turned(turned);
    for (const auto& x : test::random_free_states(plain, p.initial_state, 0.5, 20, 21)) {
      std::vector<double> k(plain.k_ranges.size(), 0.4);
      k[1] = 0.05;
      const FieldEvaluation e = evaluate_field(turned, x, k, ws_turned);
      evaluate_field(plain, x, k, ws_plain);
      std::vector<double> f(turned.n);
      field_velocity(e, ws_turned, f);
      double l_direct = 0.0, along = 0.0, plain2 = 0.0, turned2 = 0.0;
      for (std::size_t q = 0; q < turned.n; ++q) {
        l_direct += ws_turned.grad_a[q] * f[q];
        along += ws_plain.eta_direction[q] * ws_turned.eta_direction[q];
        plain2 += ws_plain.eta_direction[q] * ws_plain.eta_direction[q];
        turned2 += ws_turned.eta_direction[q] * ws_turned.eta_direction[q];
      }
      const double l = scaled_l(e, k) * std::exp(e.l_log_scale);
      CHECK(l == Approx(l_direct).epsilon(1e-8).margin(1e-12 * std::abs(e.a1 * k[0]) * std::exp(e.l_log_scale)));
      // (I + kappa R) with R skew: eta . (I + kappa R) eta = |eta|^2 (r = a / b decreases as fast),
      // and the turned direction is sqrt(1 + kappa^2) as long.
      CHECK(along == Approx(plain2).epsilon(1e-12));
      CHECK(turned2 == Approx((1.0 + 1.5 * 1.5) * plain2).epsilon(1e-12));
    }
  }
}

TEST_CASE(
    "velocity_scaling barrier_bounded: F undoes b_G^2 of the groups still arriving, and is at most 1 once all "
    "have arrived",
    "[local_barrier][scaling]") {
  const NavigationModel m = grouped_circle8();
  ControllerWorkspace ws(m);
  ControllerCommand cmd = make_command(m);
  CommandScaling bounded;
  bounded.speed_up = true;
  bounded.barrier_bounded = true;
  std::vector<double> k(m.k_ranges.size(), 1e-3);
  k[1] = 1e-6;
  const std::vector<double> headings(m.n_agents, 0.0);
  // On V, robots 1 and 2 0.3 m apart (a near pair), the others far apart: all arrived.
  std::vector<double> x = two_close_on_unit_circle();
  FieldEvaluation e = evaluate_field(m, x, k, ws.field);
  CHECK(e.speed_up_cap == 0.0);
  scale_to_unicycle(m, bounded, e, ws.field.f_hat, headings, cmd);
  CHECK(cmd.log_scale <= 1e-12);  // never faster than the field itself
  // Robot 1 moved 0.2 m inward (away from its circle, still near robot 2): its group is away.
  x[0] = 0.8;
  e = evaluate_field(m, x, k, ws.field);
  const double lb1 = ws.field.log_b_group[m.robot_group[0]];
  REQUIRE(lb1 < 0.0);
  CHECK(e.speed_up_cap == Approx(-2.0 * lb1));
  scale_to_unicycle(m, bounded, e, ws.field.f_hat, headings, cmd);
  CHECK(cmd.log_scale > 1e-3);                     // sped up ...
  CHECK(cmd.log_scale <= e.speed_up_cap + 1e-12);  // ... by at most 1 / b_G^2 of the group still arriving
}
