#pragma once
// The compiled, constant model of the navigation controller: the design's polynomials in flat
// monomial tables, the barrier factors with their orientation, the parameter box A and Pi.

#include "controller/algorithm1.hpp"
#include "controller/compiled_polynomials.hpp"
#include "controller/navigation_problem.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace hybridnav::controller {

/// Per-robot unicycle data for the feedback linearization (26) and the uniform scaling.
struct UnicycleLimits {
  double lookahead_m{0.1};      ///< L_i
  double v_max_mps{0.2};        ///< vmax_i
  double omega_max_radps{3.6};  ///< wmax_i
};

/// Everything the controller tick reads; built once, never changed.
struct NavigationModel {
  std::size_t n_agents{0};
  std::size_t n{0};  ///< state dimension 2N
  std::size_t s{0};  ///< number of target polynomials
  std::size_t h{0};  ///< number of columns of g

  CompiledPolynomials p;    ///< p(x) and its sparse Jacobian J
  CompiledPolynomials f_b;  ///< f_b(x), n outputs
  CompiledPolynomials g;    ///< the nonzero entries of g(x), entry e at (g_row[e], g_col[e])
  std::vector<std::uint32_t> g_row, g_col;
  CompiledPolynomials lambda;  ///< the nonzero entries of Lambda(x), at (lambda_row[e], lambda_col[e])
  std::vector<std::uint32_t> lambda_row, lambda_col;

  CompiledPolynomials obstacles;  ///< s_w(x, y), one output per obstacle, in local x, y
  std::vector<std::string> obstacle_names;
  std::vector<double> obstacle_sign;  ///< +-1 per (agent, obstacle): sign * s_w > 0 is free
  std::vector<double> radii_m;        ///< collision radius r_i of each agent

  BarrierKind barrier{BarrierKind::Product};  ///< how the factors combine into b
  double local_margin_m{0.0};                 ///< local barrier: the margin the default deltas come from (m)
  double local_pair_delta_m2{0.0};            ///< local barrier: delta of every pair factor (m^2); 0: from the margin
  std::vector<double> obstacle_delta;         ///< local barrier: delta per (agent, obstacle), like obstacle_sign
  double local_slide{0.0};          ///< local barrier: kappa of the slide along g's idle columns (chi units), 0: off
  double local_swirl{0.0};          ///< local barrier: kappa of the swirl (LocalBarrierSettings::swirl)
  bool local_yield_release{false};  ///< b per group: the yield release (LocalBarrierSettings::yield_release)
  double local_cutoff_m{0.0};       ///< local barrier: pairs farther apart than this have factor >= delta
  /// Local barrier: the group of each robot (robots tied by a target row or by Lambda share one;
  /// each group's block of f uses b_G, the product of the factors that touch the group).
  std::vector<std::uint32_t> robot_group;
  std::vector<std::uint32_t> row_group;  ///< the group of each target row's robots
  /// Local barrier: each group's block of f uses its own b_G, and its patrol term yields
  /// (docs/controller.md, "b per robot group"); controller.local_barrier.scope or tuning: auto.
  bool grouped_barrier{false};
  std::size_t n_groups{0};

  HybridSettings hybrid;  ///< mu, dwell, tolerances, chi scaling
  /// For each column c of g, the target rows r (of p) sharing a robot with the column:
  /// column_rows[column_row_offsets[c] .. column_row_offsets[c + 1]) (ArriveThenPatrol).
  std::vector<std::uint32_t> column_row_offsets, column_rows;
  std::vector<ParameterRange> k_ranges;  ///< A and Pi for k = (gamma1, gamma2, chi_1..chi_h)
  double log_b_min{0.0};                 ///< log of b_min in rho (24), see with_resolved_b_min
  bool auto_tuned{false};                ///< k_ranges, chi scaling, mu and b_min come from auto_tune
  std::vector<UnicycleLimits> unicycle;  ///< per agent

  /// Number of barrier factors: N W + N (N - 1) / 2.
  std::size_t factor_count() const { return n_agents * obstacle_names.size() + n_agents * (n_agents - 1) / 2; }
  /// Human name of barrier factor index f (as enumerated by for_each_factor order).
  std::string factor_name(std::size_t f) const;
  /// The initial parameter k(0).
  std::vector<double> initial_k() const;
};

/// Local barrier: delta of the pair factor of robots i and j (m^2).
inline double pair_delta(const NavigationModel& m, std::size_t i, std::size_t j) {
  if (m.local_pair_delta_m2 > 0) return m.local_pair_delta_m2;
  const double r = m.radii_m[i] + m.radii_m[j];
  return m.local_margin_m * (2.0 * r + m.local_margin_m);
}

/// log b from all factors in enumeration order (each > 0): sum log(factor) for the product
/// barrier, sum log sigma_delta(factor) for the local one.
double log_barrier(const NavigationModel& model, std::span<const double> factors);

/// Compiles problem and design into a model. Obstacle sides marked "initial" are taken from the
/// initial state per agent. b_min is 1 (log 0) in this draft: with_resolved_b_min (feasibility.hpp)
/// makes the model to run from it and the feasibility checks. Throws DesignError with a clear message.
NavigationModel compile_model(const NavigationProblem& problem, const Design& design,
                              const std::vector<UnicycleLimits>& unicycle);

/// log b and the barrier factors at x: fills factor values (oriented; > 0 in free space) in
/// enumeration order: for each agent i, each obstacle w; then each pair i < j.
void barrier_factors(const NavigationModel& model, std::span<const double> x, std::span<double> factors);

}  // namespace hybridnav::controller
