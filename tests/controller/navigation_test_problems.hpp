#pragma once
// The paper's Examples 1-3 as navigation problems (the data of scenarios/paper/*.yaml), and a
// large random problem, for the controller tests.

#include "controller/algorithm1.hpp"
#include "controller/feasibility.hpp"
#include "controller/navigation_model.hpp"
#include "controller/polynomial_parser.hpp"

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace hybridnav::test {

using controller::NavigationProblem;
using controller::Polynomial;

inline Polynomial agents_poly(const std::string& text, std::size_t n_agents) {
  return controller::parse_polynomial(text, controller::VariableSet::agents(n_agents));
}

inline void add_workspace_walls(NavigationProblem& p, double xmax = 1.4, double ymax = 0.8) {
  const auto xy = controller::VariableSet::planar();
  const std::string xs = std::to_string(xmax), ys = std::to_string(ymax);
  p.obstacles.push_back({"s1", controller::parse_polynomial("x - " + xs, xy), 0});
  p.obstacles.push_back({"s2", controller::parse_polynomial("x + " + xs, xy), 0});
  p.obstacles.push_back({"s3", controller::parse_polynomial("y + " + ys, xy), 0});
  p.obstacles.push_back({"s4", controller::parse_polynomial("y - " + ys, xy), 0});
}

inline NavigationProblem example1_problem() {
  NavigationProblem p;
  p.n_agents = 4;
  const char* targets[] = {"x1 + 1", "y1 + 1/2", "x2 - 1", "y2 - 1/2", "x3 + 1", "y3 - 1/2", "x4 - 1", "y4 + 1/2"};
  for (const char* t : targets) {
    p.targets.push_back(agents_poly(t, 4));
    p.target_labels.push_back(t);
  }
  add_workspace_walls(p);
  p.collision_radii_m.assign(4, 0.15);
  p.initial_state = {-1.2, 0, -0.4, 0, 0.4, 0, 1.2, 0};
  p.hybrid.mu = 0.01;
  p.hybrid.gamma1 = {1e-3, 1e3, 1.0, 1.0, 0.0};
  p.hybrid.gamma2 = {1e-3, 1e3, 0.5, 1.0, 0.0};
  return p;
}

inline NavigationProblem example2_problem(bool explicit_data) {
  NavigationProblem p;
  p.n_agents = 3;
  for (int i = 1; i <= 3; ++i) {
    const std::string s = std::to_string(i);
    p.targets.push_back(agents_poly("x" + s + "^4 - x" + s + "^2 + y" + s + "^2 - 1/100", 3));
    p.target_labels.push_back("robot " + s + " curve");
  }
  add_workspace_walls(p);
  p.collision_radii_m.assign(3, 0.15);
  p.initial_state = {-0.5, 0.5, 0, 0.5, 0.5, 0.5};
  p.hybrid.gamma1 = {1e3, 1e6, 1e3, 1.0, 0.0};
  p.hybrid.gamma2 = {1e-3, 1e3, 1e-2, 1.0, 0.0};
  p.hybrid.chi = {{-1e3, 1e3, 1.0, 1.0, 1.0}};
  if (explicit_data) {
    controller::ExplicitDesignData e;
    e.g = controller::PolynomialMatrix(6, 3);
    e.lambda = controller::PolynomialMatrix(3, 3);
    for (int i = 1; i <= 3; ++i) {
      const std::string s = std::to_string(i);
      e.f_b.push_back(agents_poly("-x" + s + "^7 + 3/2*x" + s + "^5 - y" + s + "^2*x" + s + "^3 - 49/100*x" + s +
                                      "^3 + 1/4*y" + s + "^2*x" + s + " - 1/200*x" + s,
                                  3));
      e.f_b.push_back(agents_poly("-1/2*y" + s + "^3 + 1/4*x" + s + "^2*y" + s + " + 1/200*y" + s, 3));
      const std::size_t col = 3 - static_cast<std::size_t>(i);  // the paper's column order
      e.g(2 * (i - 1), col) = agents_poly("y" + s, 3);
      e.g(2 * (i - 1) + 1, col) = agents_poly("x" + s + " - 2*x" + s + "^3", 3);
      e.lambda(i - 1, i - 1) = agents_poly("x" + s + "^2*(1 - 2*x" + s + "^2)^2 + y" + s + "^2", 3);
    }
    p.explicit_design = e;
  } else {
    p.weight_matrix.assign(36, controller::Rational(0));
    for (int i = 0; i < 6; ++i) p.weight_matrix[i * 6 + i] = controller::Rational(1, 4);
  }
  return p;
}

inline NavigationProblem example3_problem(bool explicit_data) {
  NavigationProblem p;
  p.n_agents = 3;
  p.targets = {agents_poly("x1^2 + y1^2 - 1/8", 3), agents_poly("(x1 - x2)^2 + (y1 - y2)^2 - 1/4", 3),
               agents_poly("(x1 - x3)^2 + (y1 - y3)^2 - 1/4", 3)};
  p.target_labels = {"leader circle", "formation 1", "formation 2"};
  add_workspace_walls(p);
  p.collision_radii_m.assign(3, 0.15);
  p.initial_state = {-1, -0.6, -0.5, 0, -1, 0.6};
  p.hybrid.gamma1 = {1e-3, 1e3, 1e3, 1.0, 0.0};
  p.hybrid.gamma2 = {1e-3, 1e3, 1e-3, 1.0, 0.0};
  p.hybrid.chi = {{-1e3, 1e3, 0.0, 1.0, 0.0}, {-1e3, 1e3, 0.0, 1.0, 0.0}, {-1e3, 1e3, 1.0, 1.0, 1.0}};
  if (explicit_data) {
    controller::ExplicitDesignData e;
    const char* fb[] = {
        "-1/2*x1^3 - y1^2*x1 + 1/16*x1",
        "1/16*y1 - 1/2*y1^3",
        "-1/2*x2^3 + 3/2*x1*x2^2 - 3/2*x1^2*x2 - y1^2*x2 - y2^2*x2 + 2*y1*y2*x2 + 1/8*x2 + x1*y2^2 - 1/16*x1 - "
        "2*x1*y1*y2",
        "-1/2*y2^3 + 3/2*y1*y2^2 - 3/2*y1^2*y2 + 1/8*y2 - 1/16*y1",
        "-1/2*x3^3 + 3/2*x1*x3^2 - 3/2*x1^2*x3 - y1^2*x3 - y3^2*x3 + 2*y1*y3*x3 + 1/8*x3 + x1*y3^2 - 1/16*x1 - "
        "2*x1*y1*y3",
        "-1/2*y3^3 + 3/2*y1*y3^2 - 3/2*y1^2*y3 + 1/8*y3 - 1/16*y1"};
    for (const char* f : fb) e.f_b.push_back(agents_poly(f, 3));
    const char* g[6][3] = {{"0", "0", "y1"},        {"0", "0", "-x1"},      {"0", "y1 - y2", "y2"},
                           {"0", "x2 - x1", "-x2"}, {"y1 - y3", "0", "y3"}, {"x3 - x1", "0", "-x3"}};
    e.g = controller::PolynomialMatrix(6, 3);
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < 3; ++c) e.g(r, c) = agents_poly(g[r][c], 3);
    }
    e.lambda = controller::PolynomialMatrix(3, 3);
    e.lambda(0, 0) = agents_poly("x1^2 + y1^2", 3);
    e.lambda(1, 1) = agents_poly("(x1 - x2)^2 + (y1 - y2)^2", 3);
    e.lambda(2, 2) = agents_poly("(x1 - x3)^2 + (y1 - y3)^2", 3);
    p.explicit_design = e;
  } else {
    // W = 1/4 [[1,1,1],[1,2,1],[1,1,2]] (x) I_2 (NOTES.md).
    const int m[3][3] = {{1, 1, 1}, {1, 2, 1}, {1, 1, 2}};
    p.weight_matrix.assign(36, controller::Rational(0));
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        for (int d = 0; d < 2; ++d) p.weight_matrix[(2 * a + d) * 6 + 2 * b + d] = controller::Rational(m[a][b], 4);
      }
    }
  }
  return p;
}

/// N robots, each patrolling its own circle, on a grid in a large walled workspace.
inline NavigationProblem grid_problem(std::size_t n_agents, double spacing = 1.0) {
  NavigationProblem p;
  p.n_agents = n_agents;
  const auto side = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n_agents))));
  for (std::size_t i = 0; i < n_agents; ++i) {
    const double cx = spacing * static_cast<double>(i % side);
    const double cy = spacing * static_cast<double>(i / side);
    const std::string s = std::to_string(i + 1);
    p.targets.push_back(agents_poly(
        "(x" + s + " - " + std::to_string(cx) + ")^2 + (y" + s + " - " + std::to_string(cy) + ")^2 - 1/16", n_agents));
    p.target_labels.push_back("robot " + s + " circle");
    p.initial_state.push_back(cx + 0.3);
    p.initial_state.push_back(cy);
  }
  const auto xy = controller::VariableSet::planar();
  const double far = spacing * static_cast<double>(side) + 1.0;
  p.obstacles.push_back({"x_max", controller::parse_polynomial(std::to_string(far) + " - x", xy), 1});
  p.obstacles.push_back({"x_min", controller::parse_polynomial("x + 1", xy), 1});
  p.obstacles.push_back({"y_max", controller::parse_polynomial(std::to_string(far) + " - y", xy), 1});
  p.obstacles.push_back({"y_min", controller::parse_polynomial("y + 1", xy), 1});
  p.collision_radii_m.assign(n_agents, 0.15);
  return p;
}

/// Design, compile and resolve b_min (from one sampled point of V: enough unless b_min is
/// "target").
inline controller::NavigationModel compile(const NavigationProblem& p) {
  const controller::Design d = controller::build_design(p);
  const controller::NavigationModel draft =
      controller::compile_model(p, d, std::vector<controller::UnicycleLimits>(p.n_agents));
  return controller::with_resolved_b_min(draft, controller::check_feasibility(draft, p.initial_state, 1));
}

/// Random collision-free states near x0 (each coordinate moved by up to +-spread).
inline std::vector<std::vector<double>> random_free_states(const controller::NavigationModel& m,
                                                           const std::vector<double>& x0, double spread,
                                                           std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-spread, spread);
  std::vector<std::vector<double>> out;
  std::vector<double> factors(m.factor_count());
  while (out.size() < count) {
    std::vector<double> x = x0;
    for (double& v : x) v += u(rng);
    controller::barrier_factors(m, x, factors);
    bool free = true;
    for (double f : factors) free = free && f > 1e-3;
    if (free) out.push_back(x);
  }
  return out;
}

}  // namespace hybridnav::test
