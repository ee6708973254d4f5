// Assumption 3 is checked on sampled points of V. Robots that start bunched on one curve must not
// make a feasible target set look infeasible: the check spreads them along the curve.

#include "controller/feasibility.hpp"
#include "navigation_test_problems.hpp"

#include <catch2/catch.hpp>

using namespace hybridnav;
using namespace hybridnav::controller;

TEST_CASE("feasibility: four robots bunched on one ellipse have a collision-free point of V for every seed",
          "[feasibility]") {
  NavigationProblem p;
  p.n_agents = 4;
  for (std::size_t i = 0; i < 4; ++i) {
    const std::string k = std::to_string(i + 1);
    p.targets.push_back(test::agents_poly("25/16*x" + k + "^2 + 4*y" + k + "^2 - 1", 4));
    p.target_labels.push_back("robot " + k + " ellipse");
  }
  // Bunched near the east end (scenarios/baselines/ellipse4.yaml): pairs 0.2 m apart are free.
  p.initial_state = {0.55, 0.0, 1.05, 0.05, 0.6, 0.35, 1.0, -0.3};
  p.collision_radii_m.assign(4, 0.1);
  const NavigationModel m = compile_model(p, build_design(p), std::vector<UnicycleLimits>(4));
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    INFO("seed " << seed);
    const FeasibilityReport r = check_feasibility(m, p.initial_state, 40, seed * 0x9e3779b97f4a7c15ULL);
    CHECK(r.errors.empty());
    bool some_free = false;
    for (bool f : r.sample_collision_free) some_free = some_free || f;
    CHECK(some_free);
  }
  // Two robots sent to the same point stay infeasible: the search does not invent a free point.
  NavigationProblem q;
  q.n_agents = 2;
  for (const char* t : {"x1 - 0.5", "y1", "x2 - 0.5", "y2"}) q.targets.push_back(test::agents_poly(t, 2));
  q.target_labels.assign(4, "point");
  q.initial_state = {0.0, 0.0, 1.0, 0.0};
  q.collision_radii_m.assign(2, 0.1);
  const NavigationModel mq = compile_model(q, build_design(q), std::vector<UnicycleLimits>(2));
  CHECK_FALSE(check_feasibility(mq, q.initial_state, 40, 7).errors.empty());
}
