#pragma once
// The jump map (10b): k+ = argmin of Pi over Xi(x) = { kappa in A : l(x, kappa) <= -rho(x) },
// solved exactly. l is linear in (gamma1, gamma2) and does not depend on chi, so the problem
// splits into a 2-D quadratic program in (gamma1, gamma2) and a clamp for each chi.

#include "controller/navigation_field.hpp"
#include "controller/navigation_problem.hpp"

#include <span>

namespace hybridnav::controller {

/// The (gamma1, gamma2) part of the jump problem: minimise
/// w1 (g1 - c1)^2 + w2 (g2 - c2)^2 over the box, subject to a1 g1 + a2 g2 <= -r.
struct GammaProblem {
  double a1{0.0};
  double a2{0.0};
  double r{0.0};
  ParameterRange gamma1;
  ParameterRange gamma2;
  double current_g1{1.0};  ///< tie-break when Pi does not decide (zero weights)
  double current_g2{1.0};
};

struct GammaSolution {
  double g1{0.0};
  double g2{0.0};
  /// Xi is empty: no point of the box satisfies the constraint. Then (g1, g2) is the admissible
  /// corner that makes l smallest (the documented fallback).
  bool xi_empty{false};
};

/// Solves the 2-D problem exactly (closed form on the active constraint).
GammaSolution solve_gamma_problem(const GammaProblem& problem);

/// The chi part: each chi_c minimises w_c (kappa - c_c)^2 on [min, max] (kept as is when w_c = 0).
double jump_chi(const ParameterRange& range, double current);

/// Pi(kappa) = sum_j w_j (kappa_j - c_j)^2.
double jump_objective(std::span<const ParameterRange> ranges, std::span<const double> kappa);

/// The whole jump map at a field evaluation: writes k+ and returns whether Xi was empty.
bool jump_map(const NavigationModel& model, const FieldEvaluation& eval, std::span<const double> k,
              std::span<double> k_plus);

}  // namespace hybridnav::controller
