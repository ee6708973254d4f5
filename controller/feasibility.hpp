#pragma once
// Feasibility diagnostics before a run: points of the target set V (Newton projection from the
// initial state), Lambda + Lambda^T positive definite there, Assumption 3 (the barrier factors on
// their free sides on V), and a collision-free initial state.

#include "controller/navigation_model.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace hybridnav::controller {

/// The outcome of the checks: errors stop a run, warnings are printed.
struct FeasibilityReport {
  std::vector<std::string> errors;
  std::vector<std::string> warnings;
  std::vector<std::vector<double>> target_samples;  ///< points of V found (2N coordinates each)
  std::vector<bool> sample_collision_free;          ///< per sample: every factor > 0
  double min_log_b_on_target{0.0};                  ///< log of the smallest b over collision-free samples
  bool target_found{false};
  double log_b_initial{0.0};  ///< log b(x0), when the initial state is collision-free
  bool initial_collision_free{false};
};

/// log b_min as the draft model's hybrid settings choose: b at the initial state, the least b over
/// the report's collision-free points of V, or the given value. Throws DesignError when the choice
/// has no value (an initial collision, no collision-free point of V, a value <= 0).
double resolved_log_b_min(const NavigationModel& draft, const FeasibilityReport& report);

/// The model to run: the draft (compile_model's, b_min = 1, which the feasibility check reads)
/// with log b_min = resolved_log_b_min(draft, report). The draft is not changed.
NavigationModel with_resolved_b_min(const NavigationModel& draft, const FeasibilityReport& report);

/// Whether the problem is large enough (more than 256 state dimensions) that the projection onto
/// V and the eigenvalues of Lambda are computed on its connected components, block by block.
bool works_by_components(const NavigationModel& model);

/// Smallest and largest (at least 0) eigenvalue of Lambda + Lambda^T, from the nonzero entries lam
/// of Lambda at a point, computed block by block over the problem's connected components.
std::pair<double, double> lambda_eigen_range_by_components(const NavigationModel& model, std::span<const double> lam);

/// Projects x onto V = {p = 0} by Gauss-Newton with the pseudo-inverse of J; true when |p| < tol.
bool project_onto_target(const NavigationModel& model, std::vector<double>& x, double tol = 1e-11,
                         int max_iterations = 100);

/// Runs every check; samples up to max_samples points of V (seeded, deterministic).
FeasibilityReport check_feasibility(const NavigationModel& model, const std::vector<double>& x0,
                                    std::size_t max_samples = 40, std::uint64_t seed = 1);

}  // namespace hybridnav::controller
