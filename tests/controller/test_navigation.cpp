// Algorithm 1, the barrier, the field and l, the jump map, the controller step and the unicycle
// layer, on the paper's examples and on random and large problems.

#include "controller/controller_step.hpp"
#include "controller/feasibility.hpp"
#include "controller/hybrid_jump.hpp"
#include "navigation_test_problems.hpp"

#include <catch2/catch.hpp>

#include "allocation_counter.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <random>

using namespace hybridnav;
using namespace hybridnav::controller;
using hybridnav::test::compile;

namespace {

double eval(const Polynomial& p, const std::vector<double>& x) { return p.evaluate(std::span<const double>(x)); }

// grad V(x) = 2 J^T p, from the exact polynomials, independently of the compiled model.
std::vector<double> grad_v(const Design& d, const std::vector<double>& x) {
  std::vector<double> g(d.jacobian.cols, 0.0);
  for (std::size_t r = 0; r < d.jacobian.rows; ++r) {
    const double pr = eval(d.p[r], x);
    for (std::size_t c = 0; c < d.jacobian.cols; ++c) {
      if (!d.jacobian(r, c).is_zero()) g[c] += 2.0 * pr * eval(d.jacobian(r, c), x);
    }
  }
  return g;
}

std::vector<double> random_k(const NavigationModel& m, std::mt19937_64& rng) {
  std::vector<double> k(m.k_ranges.size());
  for (std::size_t j = 0; j < k.size(); ++j) {
    const auto& r = m.k_ranges[j];
    if (j < 2) {
      std::uniform_real_distribution<double> u(std::log(r.min), std::log(r.max));
      k[j] = std::exp(u(rng));
    } else {
      std::uniform_real_distribution<double> u(-2.0, 2.0);
      k[j] = u(rng);
    }
  }
  return k;
}

}  // namespace

TEST_CASE("closed-form Algorithm 1 satisfies both identities exactly", "[algorithm1]") {
  for (const auto& p : {test::example1_problem(), test::example2_problem(false), test::example3_problem(false)}) {
    const Design d = build_design(p);
    CHECK(check_identities(d).empty());
    CHECK(d.g.rows == 2 * p.n_agents);
  }
  // Random curves and distance constraints: each robot on a random cubic, a few tied in pairs.
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> coef(-3, 3);
  for (int trial = 0; trial < 20; ++trial) {
    NavigationProblem p;
    p.n_agents = 3;
    const auto agents = VariableSet::agents(3);
    for (int i = 1; i <= 2; ++i) {
      const std::string s = std::to_string(i);
      std::string text = "x" + s + "^2 + y" + s + "^2 - 1";
      text += " + " + std::to_string(coef(rng)) + "/7*x" + s + "^3";
      text += " + " + std::to_string(coef(rng)) + "/5*x" + s + "*y" + s;
      p.targets.push_back(parse_polynomial(text, agents));
    }
    p.targets.push_back(parse_polynomial("(x2 - x3)^2 + (y2 - y3)^2 - 1/4", agents));
    p.target_labels = {"a", "b", "c"};
    p.initial_state = {0.9, 0.1, -0.3, 0.8, 0.2, 0.5};
    const Design d = build_design(p);
    CAPTURE(trial, d.p[0].to_string(agents));
    CHECK(check_identities(d).empty());
    // h = n - rank J = 6 - 3.
    CHECK(d.g.cols == 3);
  }
}

TEST_CASE("g falls back to generalized cross products when tangents and rotations do not span", "[algorithm1]") {
  // x1 + x2 = 1 ties two robots by a constraint that no rotation or translation keeps: the local
  // tangents give two fields, the third comes from J's minors.
  NavigationProblem p;
  p.n_agents = 2;
  p.targets = {test::agents_poly("x1 + x2 - 1", 2)};
  p.target_labels = {"sum"};
  p.initial_state = {0.2, 0.3, 0.9, -0.4};
  const Design d = build_design(p);
  CHECK(check_identities(d).empty());
  REQUIRE(d.g.cols == 3);
  bool cross_product = false;
  for (const auto& label : d.g_labels) cross_product = cross_product || label.find("generalized cross product") == 0;
  CHECK(cross_product);
  // And the columns span the null space: rank 3 at a generic point.
  Eigen::MatrixXd g(4, 3);
  const std::vector<double> x = {0.3, -0.7, 1.1, 0.2};
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 3; ++c) g(r, c) = d.g(r, c).is_zero() ? 0.0 : d.g(r, c).evaluate(std::span<const double>(x));
  }
  CHECK(Eigen::FullPivLU<Eigen::MatrixXd>(g).rank() == 3);
}

TEST_CASE("the closed form reproduces the paper's Lambda and g", "[algorithm1]") {
  const auto v = VariableSet::agents(3);
  const Design d2 = build_design(test::example2_problem(false));  // W = I / 4
  CHECK(d2.lambda(0, 0) == parse_polynomial("x1^2*(1 - 2*x1^2)^2 + y1^2", v));
  CHECK(d2.lambda(2, 2) == parse_polynomial("x3^2*(1 - 2*x3^2)^2 + y3^2", v));
  CHECK(d2.lambda(0, 1).is_zero());
  REQUIRE(d2.g.cols == 3);
  CHECK(d2.g(0, 0) == parse_polynomial("y1", v));  // the consistent column of NOTES 1
  CHECK(d2.g(1, 0) == parse_polynomial("x1 - 2*x1^3", v));
  const Design d3 = build_design(test::example3_problem(false));  // W of NOTES.md
  CHECK(d3.lambda(0, 0) == parse_polynomial("x1^2 + y1^2", v));
  CHECK(d3.lambda(1, 1) == parse_polynomial("(x1 - x2)^2 + (y1 - y2)^2", v));
  CHECK(d3.lambda(2, 2) == parse_polynomial("(x1 - x3)^2 + (y1 - y3)^2", v));
  CHECK(d3.lambda(0, 1).is_zero());
  CHECK(d3.lambda(1, 2).is_zero());
  REQUIRE(d3.g.cols == 3);
  // Followers turn about the leader; the last column turns everyone about the origin.
  CHECK(d3.g(2, 0) == parse_polynomial("y2 - y1", v));
  CHECK(d3.g(4, 2) == parse_polynomial("y3", v));
  CHECK(d3.g(5, 2) == parse_polynomial("-x3", v));
  // Example 1: no freedom, no chi.
  CHECK(build_design(test::example1_problem()).g.cols == 0);
}

TEST_CASE("the paper's explicit data pass; corrupted data fail with component and residual", "[algorithm1]") {
  const auto v = VariableSet::agents(3);
  CHECK(check_identities(build_design(test::example2_problem(true))).empty());
  CHECK(check_identities(build_design(test::example3_problem(true))).empty());
  NavigationProblem bad = test::example2_problem(true);
  bad.explicit_design->f_b[0] += parse_polynomial("x1", v);
  const auto f = check_identities(build_design(bad));
  REQUIRE(f.size() == 1);
  CHECK(f[0].component == "(J f_b + Lambda p)[1]");
  CHECK(f[0].residual == parse_polynomial("(4*x1^3 - 2*x1)*x1", v));
  NavigationProblem bad_g = test::example3_problem(true);
  bad_g.explicit_design->g(0, 2) = parse_polynomial("y1 + 1", v);  // no longer tangent to the circle
  const auto fg = check_identities(build_design(bad_g));
  REQUIRE(fg.size() == 3);  // every row involves robot 1
  CHECK(fg[0].component == "(J g)[1, 3]");
  CHECK(fg[0].residual == parse_polynomial("2*x1", v));
}

TEST_CASE("l from the closed form equals grad V . f", "[field]") {
  std::mt19937_64 rng(5);
  for (const auto& p : {test::example1_problem(), test::example2_problem(true), test::example3_problem(true)}) {
    const Design d = build_design(p);
    const NavigationModel m = compile(p);
    FieldWorkspace ws(m);
    std::vector<double> f(m.n);
    for (const auto& x : test::random_free_states(m, p.initial_state, 0.15, 40, rng())) {
      const std::vector<double> k = random_k(m, rng);
      const FieldEvaluation e = evaluate_field(m, x, k, ws);
      REQUIRE_FALSE(e.collision);
      field_velocity(e, ws, f);
      const std::vector<double> gv = grad_v(d, x);
      double direct = 0.0, scale = 0.0;
      for (std::size_t i = 0; i < m.n; ++i) {
        direct += gv[i] * f[i];
        scale += std::abs(gv[i] * f[i]);
      }
      const double closed = std::exp(e.l_log_scale) * scaled_l(e, k);
      CHECK(closed == Approx(direct).margin(1e-9 * scale + 1e-300));
    }
  }
}

TEST_CASE("Proposition 2: r = a / b does not increase along -eta", "[field]") {
  std::mt19937_64 rng(9);
  for (const auto& p : {test::example1_problem(), test::example2_problem(true), test::example3_problem(true)}) {
    const NavigationModel m = compile(p);
    FieldWorkspace ws(m);
    std::vector<double> eta(m.n), eta2(m.n);
    for (const auto& x : test::random_free_states(m, p.initial_state, 0.2, 40, rng())) {
      const double r = barrier_potential(m, x, ws, eta);
      double norm2 = 0.0;
      for (double e : eta) norm2 += e * e;
      if (norm2 == 0.0) continue;
      // eta is grad r: a central difference along eta matches |eta|^2.
      const double h = 1e-6 / std::sqrt(norm2);
      std::vector<double> xp = x, xm = x;
      for (std::size_t i = 0; i < m.n; ++i) {
        xp[i] += h * eta[i];
        xm[i] -= h * eta[i];
      }
      const double rp = barrier_potential(m, xp, ws, eta2);
      const double rm = barrier_potential(m, xm, ws, eta2);
      CHECK((rp - rm) / (2 * h) == Approx(norm2).epsilon(1e-4));
      // A small step along -eta lowers r.
      CHECK(rm < r);
    }
  }
}

TEST_CASE("the jump map is optimal against brute force", "[jump]") {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int constrained = 0, empty = 0;
  for (int trial = 0; trial < 300; ++trial) {
    GammaProblem p;
    p.a1 = -std::exp(4 * u(rng) - 2);  // l decreases with gamma1
    p.a2 = (u(rng) - 0.5) * std::exp(4 * u(rng) - 2);
    p.r = std::exp(6 * u(rng) - 3);
    p.gamma1 = {0.1 + u(rng), 2 + 3 * u(rng), 1.0, 0.5 + u(rng), 4 * u(rng) - 1};
    p.gamma2 = {0.05 + u(rng), 1.5 + 2 * u(rng), 1.0, 0.5 + u(rng), 3 * u(rng) - 1};
    const GammaSolution s = solve_gamma_problem(p);
    auto pi = [&](double g1, double g2) {
      return p.gamma1.weight * (g1 - p.gamma1.target) * (g1 - p.gamma1.target) +
             p.gamma2.weight * (g2 - p.gamma2.target) * (g2 - p.gamma2.target);
    };
    auto l = [&](double g1, double g2) { return p.a1 * g1 + p.a2 * g2; };
    // Brute force over a fine grid of the box (and the box corners).
    double best = std::numeric_limits<double>::infinity();
    double best_l = std::numeric_limits<double>::infinity();
    const int n = 500;
    for (int i = 0; i <= n; ++i) {
      const double g1 = p.gamma1.min + (p.gamma1.max - p.gamma1.min) * i / n;
      for (int j = 0; j <= n; ++j) {
        const double g2 = p.gamma2.min + (p.gamma2.max - p.gamma2.min) * j / n;
        best_l = std::min(best_l, l(g1, g2));
        if (l(g1, g2) <= -p.r) best = std::min(best, pi(g1, g2));
      }
    }
    CAPTURE(trial, p.a1, p.a2, p.r, s.g1, s.g2);
    CHECK(s.g1 >= p.gamma1.min);
    CHECK(s.g1 <= p.gamma1.max);
    CHECK(s.g2 >= p.gamma2.min);
    CHECK(s.g2 <= p.gamma2.max);
    if (s.xi_empty) {
      ++empty;
      CHECK(best_l > -p.r);                                       // no grid point is admissible either
      CHECK(l(s.g1, s.g2) <= best_l + 1e-12 * std::abs(best_l));  // the fallback minimises l
    } else {
      CHECK(l(s.g1, s.g2) <= -p.r * (1 - 1e-9));
      if (std::isfinite(best)) CHECK(pi(s.g1, s.g2) <= best + 1e-9 * (1 + best));
      if (l(p.gamma1.target, p.gamma2.target) > -p.r) ++constrained;
    }
  }
  // The random cases exercise all three branches.
  CHECK(constrained > 20);
  CHECK(empty > 5);
}

TEST_CASE("chi jumps to the minimiser of its own term of Pi", "[jump]") {
  CHECK(jump_chi({-1, 1, 0.3, 1.0, 5.0}, 0.3) == 1.0);  // target clamped to the box
  CHECK(jump_chi({-1, 1, 0.3, 1.0, 0.25}, 0.3) == 0.25);
  CHECK(jump_chi({-1, 1, 0.3, 0.0, 0.25}, 0.7) == 0.7);  // zero weight: kept
}

TEST_CASE("the jump condition holds at t = 0 for Example 1 and a jump leaves D", "[hybrid]") {
  const NavigationProblem p = test::example1_problem();
  const NavigationModel m = compile(p);
  ControllerWorkspace ws(m);
  REQUIRE(starts_in_jump_set(m, p.initial_state, ws));
  ControllerState s = initial_controller_state(m);
  ControllerCommand cmd = make_command(m);
  const std::vector<double> headings(4, 0.0);
  controller_step(m, CommandScaling{}, s, {0.0, p.initial_state, headings}, s, cmd, ws);
  CHECK(cmd.jumped);
  CHECK_FALSE(cmd.xi_empty);
  CHECK(s.jump_count == 1);
  CHECK(cmd.k_before == std::vector<double>{1.0, 0.5});
  // After the jump l <= -rho < -mu rho: the state flows.
  const FieldEvaluation e = evaluate_field(m, p.initial_state, s.k, ws.field);
  CHECK(scaled_l(e, s.k) <= -e.rho_scaled * (1 - 1e-9));
  CHECK_FALSE(in_jump_set(m, e, s.k));
  // Pi = gamma1^2 + gamma2^2 is minimised on the constraint: smaller than k(0).
  CHECK(s.k[0] < 1.0);
  CHECK(s.k[1] == Approx(1e-3));
}

TEST_CASE("an empty Xi is flagged, and the dwell time bounds the jump rate", "[hybrid]") {
  NavigationProblem p = test::example1_problem();
  // A box so small that no gamma gives l <= -rho at the initial state: Xi is empty there.
  p.hybrid.gamma1 = {1e-3, 2e-3, 1e-3, 1.0, 0.0};
  p.hybrid.gamma2 = {0.4, 0.5, 0.5, 1.0, 0.0};
  p.hybrid.b_min_choice = BMinChoice::Value;
  p.hybrid.b_min_value = 1.0;
  p.hybrid.dwell_time_s = 0.5;
  const NavigationModel m = compile(p);
  ControllerWorkspace ws(m);
  ControllerState s = initial_controller_state(m);
  ControllerCommand cmd = make_command(m);
  const std::vector<double> headings(4, 0.0);
  controller_step(m, CommandScaling{}, s, {0.0, p.initial_state, headings}, s, cmd, ws);
  REQUIRE(cmd.jumped);
  CHECK(cmd.xi_empty);
  // The fallback is the corner of A with the smallest l: gamma1 at its top, gamma2 at its bottom.
  CHECK(s.k[0] == 2e-3);
  CHECK(s.k[1] == 0.4);
  // Still in D, but no new jump before the dwell time has passed.
  int jumps = 0;
  for (int tick = 1; tick <= 30; ++tick) {
    controller_step(m, CommandScaling{}, s, {0.033 * tick, p.initial_state, headings}, s, cmd, ws);
    jumps += cmd.jumped ? 1 : 0;
  }
  CHECK(jumps == 1);  // at t = 0.528 s, the first tick after 0.5 s
  CHECK(s.jump_count == 2);
}

TEST_CASE("no jump once V is below the tolerance (round-off near V)", "[hybrid]") {
  const NavigationProblem p = test::example1_problem();
  const NavigationModel m = compile(p);
  ControllerWorkspace ws(m);
  std::vector<double> target = {-1, -0.5, 1, 0.5, -1, 0.5, 1, -0.5};
  target[0] += 1e-8;  // V = 1e-16: l and rho are round-off here
  const std::vector<double> k = m.initial_k();
  const FieldEvaluation e = evaluate_field(m, target, k, ws.field);
  CHECK(e.V < m.hybrid.jump_v_tolerance);
  CHECK_FALSE(in_jump_set(m, e, k));
}

TEST_CASE("the field is finite for 100 robots at random collision-free states", "[field][numerics]") {
  const NavigationProblem p = test::grid_problem(100);
  const NavigationModel m = compile(p);
  REQUIRE(m.factor_count() == 100 * 4 + 100 * 99 / 2);
  ControllerWorkspace ws(m);
  ControllerState s = initial_controller_state(m);
  ControllerCommand cmd = make_command(m);
  const std::vector<double> headings(100, 0.3);
  std::mt19937_64 rng(3);
  for (const auto& x : test::random_free_states(m, p.initial_state, 0.2, 30, 17)) {
    const std::vector<double> k = random_k(m, rng);
    const FieldEvaluation e = evaluate_field(m, x, k, ws.field);
    CHECK_FALSE(e.collision);
    CHECK(std::isfinite(e.log_b));
    CHECK(std::abs(e.log_b) > 50.0);  // b itself is not representable: 4950 pair factors
    for (double v : {e.V, e.p_lambda_p, e.f_log_scale, e.l_log_scale, e.a1, e.a2, e.rho_scaled})
      CHECK(std::isfinite(v));
    for (double v : ws.field.f_hat) CHECK(std::isfinite(v));
    controller_step(m, CommandScaling{}, s, {0.0, x, headings}, s, cmd, ws);
    for (double v : cmd.u) CHECK(std::isfinite(v));
    for (const auto& c : cmd.unicycle) {
      CHECK(std::isfinite(c.v_mps));
      CHECK(std::isfinite(c.omega_radps));
    }
    // The two terms of f differ by thousands of decades: the barrier is numerically switched off.
    CHECK(cmd.field.log_barrier_scale - cmd.field.log_gamma1_b2 < -1000.0);
  }
  // b spans hundreds of decades: the diagnostics say the method stalls or is far off balance.
  const FeasibilityReport report = check_feasibility(m, p.initial_state, 2);
  bool scale_warning = false;
  for (const auto& w : report.warnings) scale_warning = scale_warning || w.find("does not scale") != std::string::npos;
  CHECK(scale_warning);
}

TEST_CASE("uniform scaling keeps every direction of travel and the limits", "[unicycle]") {
  const NavigationProblem p = test::example3_problem(true);
  NavigationModel m = compile(p);
  for (auto& u : m.unicycle) u = UnicycleLimits{0.1, 0.2, 3.6};
  ControllerWorkspace ws(m);
  ControllerCommand cmd = make_command(m);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> ang(-M_PI, M_PI);
  for (const auto& x : test::random_free_states(m, p.initial_state, 0.2, 30, 23)) {
    std::vector<double> headings(3);
    for (double& h : headings) h = ang(rng);
    const std::vector<double> k = random_k(m, rng);
    const FieldEvaluation e = evaluate_field(m, x, k, ws.field);
    std::vector<double> f(m.n);
    field_velocity(e, ws.field, f);
    for (bool speed_up : {false, true}) {
      const CommandScaling sc{speed_up, 0.5};
      scale_to_unicycle(m, sc, e, ws.field.f_hat, headings, cmd);
      const double F = std::exp(cmd.log_scale);
      double vmax = 0.0, wmax = 0.0;
      for (std::size_t i = 0; i < 3; ++i) {
        // The scaled velocity of P is F f: the same direction for every robot.
        CHECK(cmd.u[2 * i] == Approx(F * f[2 * i]).margin(1e-12));
        CHECK(cmd.u[2 * i + 1] == Approx(F * f[2 * i + 1]).margin(1e-12));
        double ux = 0, uy = 0;
        point_velocity(cmd.unicycle[i], headings[i], 0.1, ux, uy);
        CHECK(ux == Approx(cmd.u[2 * i]).margin(1e-12));
        CHECK(uy == Approx(cmd.u[2 * i + 1]).margin(1e-12));
        vmax = std::max(vmax, std::abs(cmd.unicycle[i].v_mps));
        wmax = std::max(wmax, std::abs(cmd.unicycle[i].omega_radps));
      }
      CHECK(vmax <= 0.1 * (1 + 1e-12));
      CHECK(wmax <= 1.8 * (1 + 1e-12));
      if (speed_up) {
        CHECK(std::max(vmax / 0.1, wmax / 1.8) == Approx(1.0));  // one limit is reached
      } else {
        CHECK(F <= 1.0 + 1e-12);  // only slows down, as printed
      }
    }
  }
}

TEST_CASE("feedback linearization and wheel speeds invert", "[unicycle]") {
  for (double th : {0.0, 0.7, -2.5, 3.1}) {
    const UnicycleCommand c = feedback_linearize(0.12, -0.05, th, 0.1);
    double ux = 0, uy = 0;
    point_velocity(c, th, 0.1, ux, uy);
    CHECK(ux == Approx(0.12));
    CHECK(uy == Approx(-0.05));
    const UnicycleCommand back = from_wheel_speeds(wheel_speeds(c, 0.016, 0.105), 0.016, 0.105);
    CHECK(back.v_mps == Approx(c.v_mps));
    CHECK(back.omega_radps == Approx(c.omega_radps));
  }
  const WheelSpeeds w = wheel_speeds({0.2, 0.0}, 0.016, 0.105);
  CHECK(w.left_radps == Approx(12.5));
  CHECK(w.right_radps == Approx(12.5));
}

TEST_CASE("unit-speed chi moves every column at the rate k_chi", "[field]") {
  NavigationProblem p = test::example2_problem(true);
  p.hybrid.chi_scaling = ChiScaling::UnitSpeed;
  const NavigationModel m = compile(p);
  FieldWorkspace ws(m);
  std::vector<double> x = {-0.8, 0.4, 0.1, 0.15, 0.7, -0.45};  // on or near the curve
  const std::vector<double> k = {1e3, 1e-3, 2.0, 2.0, 2.0};
  evaluate_field(m, x, k, ws);
  for (std::size_t c = 0; c < 3; ++c) CHECK(std::abs(ws.chi_effective[c]) > 0.0);
  // |g_c| chi_c = k_chi for each column.
  std::vector<double> norms(3, 0.0);
  for (std::size_t z = 0; z < ws.g_values.size(); ++z) norms[m.g_col[z]] += ws.g_values[z] * ws.g_values[z];
  for (std::size_t c = 0; c < 3; ++c) CHECK(std::sqrt(norms[c]) * ws.chi_effective[c] == Approx(2.0));
}

TEST_CASE("the controller step allocates nothing", "[hybrid][alloc]") {
  if (!test::allocation_counting_available()) {
    WARN("allocation counting is not available in sanitizer builds");
    return;
  }
  for (std::size_t n : {4u, 25u}) {
    const NavigationProblem p = test::grid_problem(n);
    const NavigationModel m = compile(p);
    ControllerWorkspace ws(m);
    ControllerState s = initial_controller_state(m);
    ControllerCommand cmd = make_command(m);
    const std::vector<double> headings(n, 0.1);
    std::vector<double> x = p.initial_state;
    test::AllocationCounter counter;
    for (int tick = 0; tick < 100; ++tick) {
      x[0] += 1e-4;
      controller_step(m, CommandScaling{}, s, {0.033 * tick, x, headings}, s, cmd, ws);
    }
    CHECK(counter.count() == 0);
    // The counter itself works: a vector allocates.
    std::vector<double> probe(10);
    CHECK(counter.count() == 1);
  }
}

TEST_CASE("feasibility: infeasible targets, collisions at the start, Assumption 3", "[feasibility]") {
  // Two contradictory targets for robot 1: V is empty.
  NavigationProblem p = test::example1_problem();
  p.targets[0] = test::agents_poly("x1 + 1", 4);
  p.targets[1] = test::agents_poly("x1 - 1", 4);
  {
    const NavigationModel m = compile(p);
    const FeasibilityReport r = check_feasibility(m, p.initial_state);
    REQUIRE_FALSE(r.errors.empty());
    CHECK(r.errors[0].find("appears empty") != std::string::npos);
  }
  // Robots 2 and 3 start 0.2 apart with a pair threshold of 0.3: an initial collision.
  NavigationProblem q = test::example1_problem();
  q.initial_state = {-1.2, 0, -0.1, 0, 0.1, 0, 1.2, 0};
  q.hybrid.b_min_choice = BMinChoice::Value;
  q.hybrid.b_min_value = 1.0;
  {
    const NavigationModel m = compile(q);
    const FeasibilityReport r = check_feasibility(m, q.initial_state);
    bool named = false;
    for (const auto& e : r.errors) named = named || e.find("robots 2 and 3") != std::string::npos;
    CHECK(named);
  }
  // With b_min from the initial state, compiling refuses the collision too.
  q.hybrid.b_min_choice = BMinChoice::Initial;
  CHECK_THROWS_WITH(compile(q), Catch::Contains("robots 2 and 3"));
  // A target outside the workspace: no point of V is collision-free.
  NavigationProblem t = test::example1_problem();
  t.targets[6] = test::agents_poly("x4 - 2", 4);
  {
    const NavigationModel m = compile(t);
    const FeasibilityReport r = check_feasibility(m, t.initial_state);
    REQUIRE_FALSE(r.errors.empty());
    CHECK(r.errors.back().find("no sampled point of V is collision-free") != std::string::npos);
    bool warned = false;
    for (const auto& w : r.warnings) warned = warned || w.find("robot 4 / obstacle 's1'") != std::string::npos;
    CHECK(warned);
  }
  // The paper's Example 2: all fine, but V holds collision configurations (NOTES 6): warnings.
  {
    const NavigationProblem e2 = test::example2_problem(true);
    const NavigationModel m = compile(e2);
    const FeasibilityReport r = check_feasibility(m, e2.initial_state);
    CHECK(r.errors.empty());
    CHECK(r.target_samples.size() > 10);
    CHECK_FALSE(r.warnings.empty());
  }
}
