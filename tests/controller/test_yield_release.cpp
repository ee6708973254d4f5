// b per group's yield release (controller.local_barrier.yield_release) and velocity_scaling
// rate_bounded: a full ring moving as a whole is not slowed, a robot closing on a slower one still
// yields, every near pair's closing rate stays O(sigma), and near point targets F makes V decay at
// 2 kRateBoundPerS at most. docs/controller.md, "The yield release" and "rate_bounded".

#include "controller/command_scaling.hpp"
#include "controller/controller_step.hpp"
#include "controller/local_barrier.hpp"
#include "navigation_test_problems.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

using namespace hybridnav;
using namespace hybridnav::controller;

namespace {

// n robots on the circle of radius r, evenly spaced, each patrolling it (its own target row), pair
// threshold 0.2 m, the local barrier with margin 0.3 m (neighbours 2 r sin(pi / n) apart are near
// pairs) and b per robot group, unit-speed chi.
NavigationModel ring(std::size_t n, double r, bool release) {
  NavigationProblem p;
  p.n_agents = n;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string s = std::to_string(i + 1);
    p.targets.push_back(test::agents_poly("x" + s + "^2 + y" + s + "^2 - " + std::to_string(r * r), n));
    p.target_labels.push_back("robot " + s);
    const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    p.initial_state.push_back(r * std::cos(a));
    p.initial_state.push_back(r * std::sin(a));
  }
  p.collision_radii_m.assign(n, 0.1);
  p.hybrid.barrier = BarrierKind::Local;
  p.hybrid.local_barrier.margin_m = 0.3;
  p.hybrid.local_barrier.yield_release = release;
  p.hybrid.chi_scaling = ChiScaling::UnitSpeed;
  NavigationModel m = test::compile(p);
  m.grouped_barrier = true;
  return m;
}

// Robot i's patrol speed as the field commands it, up to the common scale: Y_G |(g chi)_i| (m/s).
double patrol_speed(const FieldWorkspace& ws, std::size_t i) {
  const double vx = ws.h[2 * i] - ws.fb[2 * i], vy = ws.h[2 * i + 1] - ws.fb[2 * i + 1];
  return std::exp(ws.log_yield_group[i]) * std::hypot(vx, vy);
}

}  // namespace

TEST_CASE("release yield: 1 up to u = sigma / 4, sigma^2 from u = sigma, non-increasing, above patrol_yield",
          "[local_barrier][yield_release]") {
  for (double sigma : {0.05, 0.3, 0.7, 0.99}) {
    INFO("sigma " << sigma);
    CHECK(release_yield(sigma, 0.0) == 1.0);
    CHECK(release_yield(sigma, 0.25 * sigma) == 1.0);
    CHECK(release_yield(sigma, sigma) == Approx(sigma * sigma));
    CHECK(release_yield(sigma, 1.0) == Approx(sigma * sigma));
    double last = 1.0;
    for (int q = 0; q <= 200; ++q) {
      const double u = q / 200.0;
      const double y = release_yield(sigma, u);
      CHECK(y <= last + 1e-15);
      CHECK(y >= sigma * sigma - 1e-15);
      // Never below the yield without the release at the same approach cosine (head-on along x).
      CHECK(y >= patrol_yield(sigma, 1.0, 0.0, -u, std::sqrt(std::max(0.0, 1.0 - u * u))) - 1e-12);
      last = y;
    }
  }
  CHECK(release_yield(1.0, 0.9) == 1.0);  // a saturated factor does not count
}

TEST_CASE("yield release: a full ring patrolling as a whole is not slowed; without it every robot yields",
          "[local_barrier][yield_release]") {
  // 12 robots 0.414 m apart on r = 0.8 m: every neighbour is a near pair (0.2 m + 0.3 m margin) and every
  // robot closes on the one ahead with cosine cos 15 deg, so without the release each yields for good.
  const NavigationModel with = ring(12, 0.8, true);
  const NavigationModel without = ring(12, 0.8, false);
  std::vector<double> x;
  for (std::size_t i = 0; i < 12; ++i) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / 12.0;
    x.push_back(0.8 * std::cos(a));
    x.push_back(0.8 * std::sin(a));
  }
  std::vector<double> k(with.k_ranges.size(), 1.0);
  FieldWorkspace ws_with(with), ws_without(without);
  const FieldEvaluation e_with = evaluate_field(with, x, k, ws_with);
  const FieldEvaluation e_without = evaluate_field(without, x, k, ws_without);
  REQUIRE(e_with.log_b < 0.0);  // the neighbours are near pairs
  for (std::size_t i = 0; i < 12; ++i) {
    INFO("robot " << i + 1);
    CHECK(ws_with.log_yield_group[with.robot_group[i]] == 0.0);                 // full speed
    CHECK(ws_without.log_yield_group[without.robot_group[i]] < std::log(0.5));  // yields
    CHECK(patrol_speed(ws_with, i) == Approx(patrol_speed(ws_with, 0)));
  }
  // l does not involve the yield: the same with and without.
  CHECK(scaled_l(e_with, k) == Approx(scaled_l(e_without, k)).epsilon(1e-12));
}

TEST_CASE("yield release: a robot closing on a slower one still yields, and every near pair closes at O(sigma)",
          "[local_barrier][yield_release]") {
  const NavigationModel m = ring(12, 0.8, true);
  const NavigationModel off = ring(12, 0.8, false);
  std::vector<double> x0;
  for (std::size_t i = 0; i < 12; ++i) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / 12.0;
    x0.push_back(0.8 * std::cos(a));
    x0.push_back(0.8 * std::sin(a));
  }
  FieldWorkspace ws(m), ws_off(off);
  // Random states with random chi per column, so that the patrol speeds differ from robot to robot:
  // half on the circle at jittered angles (all arrived: the credit acts), half off it (crowded).
  std::vector<std::vector<double>> states = test::random_free_states(m, x0, 0.12, 20, 11);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> jitter(-0.12, 0.12);
  std::vector<double> factors(m.factor_count());
  while (states.size() < 40) {
    std::vector<double> x(24);
    for (std::size_t i = 0; i < 12; ++i) {
      const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / 12.0 + jitter(rng);
      x[2 * i] = 0.8 * std::cos(a);
      x[2 * i + 1] = 0.8 * std::sin(a);
    }
    barrier_factors(m, x, factors);
    if (*std::min_element(factors.begin(), factors.end()) > 1e-3) states.push_back(x);
  }
  std::uniform_real_distribution<double> chi(-1.0, 1.0);
  std::size_t closing_pairs = 0, slowed = 0;
  for (const auto& x : states) {
    std::vector<double> k(m.k_ranges.size(), 1.0);
    for (std::size_t c = 2; c < k.size(); ++c) k[c] = chi(rng);
    evaluate_field(m, x, k, ws);
    evaluate_field(off, x, k, ws_off);
    for (std::size_t i = 0; i < 12; ++i) {
      // Never slower than without the release.
      CHECK(ws.log_yield_group[i] >= ws_off.log_yield_group[i] - 1e-12);
    }
    for (std::size_t i = 0; i < 12; ++i) {
      for (std::size_t j = i + 1; j < 12; ++j) {
        const double dx = x[2 * i] - x[2 * j], dy = x[2 * i + 1] - x[2 * j + 1];
        const double sigma = saturation((dx * dx + dy * dy - 0.04) / pair_delta(m, i, j)).value;
        if (!(sigma < 1.0)) continue;
        const double vix = ws.h[2 * i] - ws.fb[2 * i], viy = ws.h[2 * i + 1] - ws.fb[2 * i + 1];
        const double vjx = ws.h[2 * j] - ws.fb[2 * j], vjy = ws.h[2 * j + 1] - ws.fb[2 * j + 1];
        const double yi = std::exp(ws.log_yield_group[i]), yj = std::exp(ws.log_yield_group[j]);
        // d/dt (|x_i - x_j|^2) / 2 from the yielded patrols: its closing part is at most sigma |d| (|v_i| + |v_j|).
        const double closing = -(dx * (yi * vix - yj * vjx) + dy * (yi * viy - yj * vjy));
        const double bound = sigma * std::hypot(dx, dy) * (std::hypot(vix, viy) + std::hypot(vjx, vjy));
        if (closing > 0.0) ++closing_pairs;
        CHECK(closing <= bound * (1.0 + 1e-9));
        if (yi < 0.99 || yj < 0.99) ++slowed;
      }
    }
  }
  CHECK(closing_pairs > 10);  // the states do exercise closing pairs
  CHECK(slowed > 10);         // and robots that still yield
}

TEST_CASE("velocity_scaling rate_bounded: to the limit far away, V decays at most at 2 kRateBoundPerS near the goal",
          "[local_barrier][scaling]") {
  // Two robots with point targets 1 m apart from each other, far from every pair's reach.
  NavigationProblem p;
  p.n_agents = 2;
  for (const char* t : {"x1 - 1", "y1", "x2 + 1", "y2"}) {
    p.targets.push_back(test::agents_poly(t, 2));
    p.target_labels.push_back(t);
  }
  p.initial_state = {0.0, 0.5, 0.0, -0.5};
  p.collision_radii_m.assign(2, 0.1);
  p.hybrid.barrier = BarrierKind::Local;
  p.hybrid.local_barrier.margin_m = 0.2;
  const NavigationModel m = test::compile(p);
  ControllerWorkspace ws(m);
  ControllerCommand cmd = make_command(m);
  CommandScaling scaling;
  scaling.speed_up = true;
  scaling.rate_bound_per_s = kRateBoundPerS;
  std::vector<double> k(m.k_ranges.size(), 1e-2);
  // Each robot faces its goal, so that |u| of P is its forward speed v.
  std::vector<double> headings = {std::atan2(-0.5, 1.0), std::atan2(0.5, -1.0)};
  // Far from the goals: the limit binds (0.1 m/s), far above the field's own 1e-2 x 1.1 m/s.
  std::vector<double> x = p.initial_state;
  FieldEvaluation e = evaluate_field(m, x, k, ws.field);
  scale_to_unicycle(m, scaling, e, ws.field.f_hat, headings, cmd);
  CHECK(cmd.max_speed_mps == Approx(0.5 * m.unicycle[0].v_max_mps).epsilon(1e-9));
  // 1 cm from the goals: -F l = 2 kRateBoundPerS V, i.e. each P approaches at 1 cm x 1/s.
  x = {1.0 - 0.01, 0.0, -1.0 + 0.01, 0.0};
  headings = {0.0, std::numbers::pi};
  e = evaluate_field(m, x, k, ws.field);
  scale_to_unicycle(m, scaling, e, ws.field.f_hat, headings, cmd);
  double decay = 0.0;  // -dV/dt = -2 p . J u
  for (std::size_t i = 0; i < 4; ++i) decay -= 2.0 * (i == 0 ? -0.01 : i == 2 ? 0.01 : 0.0) * cmd.u[i];
  CHECK(decay == Approx(2.0 * kRateBoundPerS * e.V).epsilon(1e-9));
  CHECK(cmd.max_speed_mps == Approx(0.01 * kRateBoundPerS).epsilon(1e-6));
  // Without the bound the same state is commanded at the limit (the jitter of to_limit).
  scaling.rate_bound_per_s = 0.0;
  scale_to_unicycle(m, scaling, e, ws.field.f_hat, headings, cmd);
  CHECK(cmd.max_speed_mps == Approx(0.5 * m.unicycle[0].v_max_mps).epsilon(1e-9));
}
