// Every controller behind the Controller interface: zero heap allocations per tick, finite
// commands within the speed limits, the hybrid controller identical to controller_step, and the
// baselines' nominal equal to the task part of the field.

#include "allocation_counter.hpp"
#include "controller/baseline_controllers.hpp"
#include "controller/controller_step.hpp"
#include "navigation_test_problems.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

using namespace hybridnav;
using namespace hybridnav::controller;

namespace {

std::vector<std::shared_ptr<const Controller>> all_controllers(std::shared_ptr<const NavigationModel> m,
                                                               UnicycleMapping mapping) {
  BaselineSettings b;
  b.mapping = mapping;
  return {std::make_shared<const HybridController>(m, CommandScaling{}),
          std::make_shared<const BarrierCertificateController>(m, CommandScaling{}, b, BarrierCertificateSettings{}),
          std::make_shared<const OrcaController>(m, CommandScaling{}, b, OrcaSettings{}, 0.033)};
}

}  // namespace

TEST_CASE("every controller's tick allocates nothing", "[controllers][alloc]") {
  if (!test::allocation_counting_available()) {
    WARN("allocation counting is not available in sanitizer builds");
    return;
  }
  for (std::size_t n : {4u, 25u}) {
    const auto m = std::make_shared<const NavigationModel>(test::compile(test::grid_problem(n, 0.4)));
    for (UnicycleMapping mapping : {UnicycleMapping::FeedbackLinearization, UnicycleMapping::SiToUni}) {
      for (const auto& c : all_controllers(m, mapping)) {
        INFO(to_string(c->type()) << ", N = " << n);
        ControllerState s = c->initial_state();
        ControllerCommand cmd = c->make_command();
        const auto scratch = c->make_scratch();
        const std::vector<double> headings(n, 0.3);
        std::vector<double> x = test::grid_problem(n, 0.4).initial_state;
        c->step(s, {0.0, x, headings}, s, cmd, *scratch);  // warm up
        test::AllocationCounter counter;
        for (int tick = 1; tick < 50; ++tick) {
          for (std::size_t i = 0; i < x.size(); i += 2) x[i] += 1e-3 * cmd.u[i];
          c->step(s, {0.033 * tick, x, headings}, s, cmd, *scratch);
        }
        CHECK(counter.count() == 0);
      }
    }
  }
}

TEST_CASE("the hybrid controller is controller_step behind the interface", "[controllers]") {
  const NavigationProblem p = test::example1_problem();  // jumps at t = 0 (docs/paper-reproduction.md)
  const auto m = std::make_shared<const NavigationModel>(test::compile(p));
  const HybridController c(m, CommandScaling{true, 0.5});
  ControllerState a = c.initial_state(), b = initial_controller_state(*m);
  ControllerCommand ca = c.make_command(), cb = make_command(*m);
  const auto scratch = c.make_scratch();
  ControllerWorkspace ws(*m);
  const std::vector<double> headings = {0.1, 1.2, -2.0, 3.0};
  std::vector<double> x = p.initial_state;
  for (int tick = 0; tick < 200; ++tick) {
    const ControllerObservation obs{0.033 * tick, x, headings};
    c.step(a, obs, a, ca, *scratch);
    controller_step(*m, CommandScaling{true, 0.5}, b, obs, b, cb, ws);
    REQUIRE(a.k == b.k);
    REQUIRE(a.jump_count == b.jump_count);
    REQUIRE(ca.u == cb.u);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] += 0.033 * ca.u[i];
  }
  CHECK(a.jump_count > 0);  // the comparison covered jumps
}

TEST_CASE("baselines: nominal is the scaled task field, commands are finite and within the limits", "[controllers]") {
  // Example 1's four point targets: f_b + g chi = -(x - target) per robot (g is empty).
  const NavigationProblem p = test::example1_problem();
  const auto m = std::make_shared<const NavigationModel>(test::compile(p));
  for (UnicycleMapping mapping : {UnicycleMapping::FeedbackLinearization, UnicycleMapping::SiToUni}) {
    for (const auto& c : all_controllers(m, mapping)) {
      if (c->type() == ControllerType::Hybrid) continue;
      INFO(to_string(c->type()));
      ControllerState s = c->initial_state();
      ControllerCommand cmd = c->make_command();
      const auto scratch = c->make_scratch();
      const std::vector<double> headings = {0.0, 1.0, 2.0, 3.0};
      c->step(s, {0.0, p.initial_state, headings}, s, cmd, *scratch);
      const auto& ws = static_cast<const BaselineScratch&>(*scratch);
      // The nominal points from each robot to its target (the robots start 0.5 m or more away).
      for (std::size_t i = 0; i < 4; ++i) {
        const double gx = ws.field.fb[2 * i], gy = ws.field.fb[2 * i + 1];
        const double nx = ws.u_nominal[2 * i], ny = ws.u_nominal[2 * i + 1];
        CHECK(gx * ny - gy * nx == Approx(0.0).margin(1e-12));  // parallel
        CHECK(gx * nx + gy * ny > 0.0);                         // same direction
      }
      CHECK(cmd.safety != SafetyStatus::NotUsed);
      for (std::size_t i = 0; i < 4; ++i) {
        CHECK(std::isfinite(cmd.unicycle[i].v_mps));
        CHECK(std::abs(cmd.unicycle[i].v_mps) <= 0.5 * m->unicycle[i].v_max_mps * (1 + 1e-12));
        CHECK(std::abs(cmd.unicycle[i].omega_radps) <= 0.5 * m->unicycle[i].omega_max_radps * (1 + 1e-12));
      }
    }
  }
}
