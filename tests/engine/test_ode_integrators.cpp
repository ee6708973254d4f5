// The kinematic mode's integrators (engine/ode_integrators.hpp) against an ODE with a known
// solution: Dormand-Prince 5(4) and RK4 show their orders when the step is halved (global error
// at a fixed end time, and the local error of one step from exact data), their dense outputs show
// the order of their interpolants, and the error control of Dormand-Prince rejects steps that are
// too long and meets its tolerance.

#include "engine/ode_integrators.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

using hybridnav::engine::DormandPrince54;
using hybridnav::engine::FixedStepRk4;
using hybridnav::engine::OdeRhs;

namespace {

// A test system with a closed-form solution:
//   (x, y): a damped rotation x' = -x / 2 - y, y' = x - y / 2, so (x, y) = e^(-t/2) (cos t, sin t)
//           from (1, 0);
//   z:      the non-autonomous z' = z cos t, so z(t) = e^(sin t) from 1.
// (On some nonlinear problems, e.g. the limit cycle r' = r (1 - r^2), Dormand-Prince's leading
// error term nearly vanishes and the steps used here would show order 6, not 5.)
void rhs(double t, std::span<const double> s, std::span<double> d) {
  d[0] = -0.5 * s[0] - s[1];
  d[1] = s[0] - 0.5 * s[1];
  d[2] = s[2] * std::cos(t);
}

std::array<double, 3> exact(double t) {
  const double decay = std::exp(-0.5 * t);
  return {decay * std::cos(t), decay * std::sin(t), std::exp(std::sin(t))};
}

double max_error(std::span<const double> s, double t) {
  const std::array<double, 3> e = exact(t);
  double m = 0.0;
  for (std::size_t i = 0; i < 3; ++i) m = std::max(m, std::abs(s[i] - e[i]));
  return m;
}

const OdeRhs kRhs = rhs;

// Dormand-Prince with tolerances so loose that every step of the requested size is accepted: a
// fixed-step method, for measuring its order.
DormandPrince54 fixed_dormand_prince() { return DormandPrince54(3, 1e12, 1e12, 10.0); }

// The error at t_end after n equal steps from the exact state at 0.
template <class Integrator>
double global_error(Integrator integrator, double t_end, int n) {
  const std::array<double, 3> x0 = exact(0.0);
  integrator.reset(kRhs, 0.0, x0);
  const double h = t_end / n;
  for (int k = 0; k < n; ++k) {
    double step = h;
    REQUIRE(integrator.try_step(kRhs, step));
  }
  REQUIRE(integrator.t() == Approx(t_end).epsilon(1e-12));
  return max_error(integrator.state(), integrator.t());
}

// One step of h from the exact state at t0: the error at the step's end, and the largest error of
// the dense output at theta = 0.1, 0.2, ..., 0.9 inside it.
struct StepErrors {
  double end{0.0};
  double dense{0.0};
};

template <class Integrator>
StepErrors one_step_errors(Integrator integrator, double t0, double h) {
  const std::array<double, 3> x0 = exact(t0);
  integrator.reset(kRhs, t0, x0);
  double step = h;
  REQUIRE(integrator.try_step(kRhs, step));
  REQUIRE(integrator.step_start() == t0);
  REQUIRE(integrator.last_step() == h);
  StepErrors e;
  e.end = max_error(integrator.state(), t0 + h);
  std::array<double, 3> u{};
  for (int j = 1; j <= 9; ++j) {
    const double theta = 0.1 * j;
    integrator.interpolate(theta, u);
    e.dense = std::max(e.dense, max_error(u, t0 + theta * h));
  }
  return e;
}

// log2 of the error ratio on halving the step: the observed order.
double observed_order(double error_h, double error_half_h) { return std::log2(error_h / error_half_h); }

}  // namespace

TEST_CASE("Dormand-Prince 5(4) is of order 5: the global error drops 32-fold on halving the step",
          "[integrator][dormand_prince]") {
  const double e1 = global_error(fixed_dormand_prince(), 2.0, 10);
  const double e2 = global_error(fixed_dormand_prince(), 2.0, 20);
  const double e3 = global_error(fixed_dormand_prince(), 2.0, 40);
  INFO("errors at t = 2 with h = 0.2, 0.1, 0.05: " << e1 << ", " << e2 << ", " << e3);
  CHECK(e3 > 1e-13);  // well above round-off, so the ratios are the method's
  CHECK(observed_order(e1, e2) == Approx(5.0).margin(0.25));
  CHECK(observed_order(e2, e3) == Approx(5.0).margin(0.25));
}

TEST_CASE("RK4 is of order 4: the global error drops 16-fold on halving the step", "[integrator][rk4]") {
  const double e1 = global_error(FixedStepRk4(3, 0.2), 2.0, 10);
  const double e2 = global_error(FixedStepRk4(3, 0.1), 2.0, 20);
  const double e3 = global_error(FixedStepRk4(3, 0.05), 2.0, 40);
  INFO("errors at t = 2 with h = 0.2, 0.1, 0.05: " << e1 << ", " << e2 << ", " << e3);
  CHECK(e3 > 1e-13);
  CHECK(observed_order(e1, e2) == Approx(4.0).margin(0.25));
  CHECK(observed_order(e2, e3) == Approx(4.0).margin(0.25));
  // The fixed step caps a longer request, and a shorter one is taken as asked.
  FixedStepRk4 rk(3, 0.1);
  rk.reset(kRhs, 0.0, exact(0.0));
  double h = 1.0;
  REQUIRE(rk.try_step(kRhs, h));
  CHECK(rk.last_step() == 0.1);
  CHECK(h == 0.1);
  h = 0.03;
  REQUIRE(rk.try_step(kRhs, h));
  CHECK(rk.last_step() == 0.03);
  CHECK(rk.t() == Approx(0.13).epsilon(1e-15));
}

TEST_CASE("one step from exact data: local errors of order 6 (Dormand-Prince) and 5 (RK4)", "[integrator]") {
  const double t0 = 0.3;
  const StepErrors dp1 = one_step_errors(fixed_dormand_prince(), t0, 0.1);
  const StepErrors dp2 = one_step_errors(fixed_dormand_prince(), t0, 0.05);
  const StepErrors dp3 = one_step_errors(fixed_dormand_prince(), t0, 0.025);
  INFO("Dormand-Prince step end: " << dp1.end << ", " << dp2.end << ", " << dp3.end);
  CHECK(observed_order(dp1.end, dp2.end) == Approx(6.0).margin(0.25));
  CHECK(observed_order(dp2.end, dp3.end) == Approx(6.0).margin(0.25));
  const StepErrors rk1 = one_step_errors(FixedStepRk4(3, 0.1), t0, 0.1);
  const StepErrors rk2 = one_step_errors(FixedStepRk4(3, 0.05), t0, 0.05);
  const StepErrors rk3 = one_step_errors(FixedStepRk4(3, 0.025), t0, 0.025);
  INFO("RK4 step end: " << rk1.end << ", " << rk2.end << ", " << rk3.end);
  CHECK(observed_order(rk1.end, rk2.end) == Approx(5.0).margin(0.25));
  CHECK(observed_order(rk2.end, rk3.end) == Approx(5.0).margin(0.25));
}

TEST_CASE("dense output: Dormand-Prince's interpolant is of order 4, RK4's cubic Hermite of order 3",
          "[integrator][dense_output]") {
  // An interpolant of order q has a local error O(h^(q+1)) inside the step: 32-fold (DP) and
  // 16-fold (Hermite) on halving h, and it is far less accurate than the step's end only for RK4's.
  const double t0 = 0.3;
  const StepErrors dp1 = one_step_errors(fixed_dormand_prince(), t0, 0.1);
  const StepErrors dp2 = one_step_errors(fixed_dormand_prince(), t0, 0.05);
  const StepErrors dp3 = one_step_errors(fixed_dormand_prince(), t0, 0.025);
  INFO("Dormand-Prince dense output: " << dp1.dense << ", " << dp2.dense << ", " << dp3.dense);
  CHECK(observed_order(dp1.dense, dp2.dense) == Approx(5.0).margin(0.25));
  CHECK(observed_order(dp2.dense, dp3.dense) == Approx(5.0).margin(0.25));
  CHECK(dp2.dense < 1e-7);
  const StepErrors rk1 = one_step_errors(FixedStepRk4(3, 0.1), t0, 0.1);
  const StepErrors rk2 = one_step_errors(FixedStepRk4(3, 0.05), t0, 0.05);
  const StepErrors rk3 = one_step_errors(FixedStepRk4(3, 0.025), t0, 0.025);
  INFO("RK4 dense output: " << rk1.dense << ", " << rk2.dense << ", " << rk3.dense);
  CHECK(observed_order(rk1.dense, rk2.dense) == Approx(4.0).margin(0.25));
  CHECK(observed_order(rk2.dense, rk3.dense) == Approx(4.0).margin(0.25));

  // The interpolants pass through the step's two ends.
  for (const bool dormand_prince : {true, false}) {
    CAPTURE(dormand_prince);
    std::array<double, 3> start{}, end{}, u{};
    double h = 0.1;
    const std::array<double, 3> x0 = exact(t0);
    if (dormand_prince) {
      DormandPrince54 dp = fixed_dormand_prince();
      dp.reset(kRhs, t0, x0);
      REQUIRE(dp.try_step(kRhs, h));
      dp.interpolate(0.0, start);
      dp.interpolate(1.0, end);
      std::copy(dp.state().begin(), dp.state().end(), u.begin());
    } else {
      FixedStepRk4 rk(3, 0.1);
      rk.reset(kRhs, t0, x0);
      REQUIRE(rk.try_step(kRhs, h));
      rk.interpolate(0.0, start);
      rk.interpolate(1.0, end);
      std::copy(rk.state().begin(), rk.state().end(), u.begin());
    }
    for (std::size_t i = 0; i < 3; ++i) {
      CHECK(start[i] == Approx(x0[i]).margin(1e-15));
      CHECK(end[i] == Approx(u[i]).margin(1e-15));
    }
  }

  // Along a whole integration the dense output stays as accurate as the steps' ends: sampled
  // between the steps, Dormand-Prince's global dense error drops 32-fold on halving h as well.
  const auto dense_global = [](int n) {
    DormandPrince54 dp = fixed_dormand_prince();
    dp.reset(kRhs, 0.0, exact(0.0));
    const double h = 2.0 / n;
    std::array<double, 3> u{};
    double worst = 0.0;
    for (int k = 0; k < n; ++k) {
      double step = h;
      REQUIRE(dp.try_step(kRhs, step));
      for (const double theta : {0.25, 0.5, 0.75}) {
        dp.interpolate(theta, u);
        worst = std::max(worst, max_error(u, dp.step_start() + theta * dp.last_step()));
      }
    }
    return worst;
  };
  const double g1 = dense_global(20), g2 = dense_global(40);
  INFO("Dormand-Prince dense output over [0, 2]: " << g1 << ", " << g2);
  CHECK(observed_order(g1, g2) == Approx(5.0).margin(0.25));
}

TEST_CASE("Dormand-Prince's error control rejects a too-long step and meets its tolerance",
          "[integrator][dormand_prince]") {
  // A first try of 1 s at a tolerance of 1e-8 is rejected, the state stays, and h shrinks.
  DormandPrince54 dp(3, 1e-8, 1e-8, 10.0);
  dp.reset(kRhs, 0.0, exact(0.0));
  double h = 1.0;
  CHECK_FALSE(dp.try_step(kRhs, h));
  CHECK(dp.t() == 0.0);
  CHECK(max_error(dp.state(), 0.0) == 0.0);
  CHECK(h < 1.0);
  CHECK(h >= 0.2);  // the controller's largest cut is to a fifth
  // Adaptive integration to t = 5: the error follows the tolerance (the controller aims at a
  // local error of the order of the tolerance per step).
  const auto adaptive_error = [](double tol, int& rejected, int& accepted) {
    DormandPrince54 a(3, tol, tol, 10.0);
    a.reset(kRhs, 0.0, exact(0.0));
    double step = 0.01;
    rejected = accepted = 0;
    while (a.t() < 5.0) {
      step = std::min(step, 5.0 - a.t());
      if (a.try_step(kRhs, step))
        ++accepted;
      else
        ++rejected;
      REQUIRE(accepted + rejected < 100000);
    }
    return max_error(a.state(), a.t());
  };
  int rej6 = 0, acc6 = 0, rej10 = 0, acc10 = 0;
  const double e6 = adaptive_error(1e-6, rej6, acc6);
  const double e10 = adaptive_error(1e-10, rej10, acc10);
  INFO("tolerance 1e-6: error " << e6 << " in " << acc6 << " steps (" << rej6 << " rejected); 1e-10: error " << e10
                                << " in " << acc10 << " steps (" << rej10 << " rejected)");
  CHECK(e6 < 1e-5);
  CHECK(e10 < 1e-9);
  CHECK(e10 < 1e-3 * e6);
  // Four decades of tolerance cost about 10^(4/5) = 6.3 times the steps for a fifth-order method.
  CHECK(static_cast<double>(acc10) / acc6 == Approx(std::pow(10.0, 0.8)).epsilon(0.35));
}
