#include "controller/hybrid_jump.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hybridnav::controller {

namespace {

// The corner of the box where a1 g1 + a2 g2 is smallest (ties: the one Pi prefers).
GammaSolution best_corner(const GammaProblem& p) {
  GammaSolution best;
  double best_l = std::numeric_limits<double>::infinity();
  double best_pi = std::numeric_limits<double>::infinity();
  for (double g1 : {p.gamma1.min, p.gamma1.max}) {
    for (double g2 : {p.gamma2.min, p.gamma2.max}) {
      const double l = p.a1 * g1 + p.a2 * g2;
      const double pi = p.gamma1.weight * (g1 - p.gamma1.target) * (g1 - p.gamma1.target) +
                        p.gamma2.weight * (g2 - p.gamma2.target) * (g2 - p.gamma2.target);
      if (l < best_l || (l == best_l && pi < best_pi)) {
        best_l = l;
        best_pi = pi;
        best.g1 = g1;
        best.g2 = g2;
      }
    }
  }
  return best;
}

double clamp_target(const ParameterRange& r, double current) {
  if (r.weight > 0) return std::clamp(r.target, r.min, r.max);
  return std::clamp(current, r.min, r.max);
}

// Minimises w_u (u - c_u)^2 + w_v (v - c_v)^2 on a_u u + a_v v = -r (|a_v| >= |a_u| > 0 or
// a_u = 0) within the box, writing u and v; false when the line misses the box. Zero weights
// fall back to the current values (Pi does not decide there).
bool minimise_on_active_line(double a_u, double a_v, double r, const ParameterRange& range_u,
                             const ParameterRange& range_v, double current_u, double current_v, double& u, double& v) {
  const double m = -a_u / a_v;  // v = b0 + m u
  const double b0 = -r / a_v;
  double lo = range_u.min;
  double hi = range_u.max;
  if (m != 0.0) {
    const double e1 = (range_v.min - b0) / m;
    const double e2 = (range_v.max - b0) / m;
    lo = std::max(lo, std::min(e1, e2));
    hi = std::min(hi, std::max(e1, e2));
  }
  if (lo > hi) return false;
  const bool any_weight = range_u.weight > 0 || range_v.weight > 0;
  const double w_u = any_weight ? range_u.weight : 1.0;
  const double w_v = range_v.weight;
  const double c_u = range_u.weight > 0 ? range_u.target : current_u;
  const double c_v = range_v.weight > 0 ? range_v.target : current_v;
  const double denom = w_u + w_v * m * m;
  u = std::clamp(denom > 0 ? (w_u * c_u - w_v * m * (b0 - c_v)) / denom : current_u, lo, hi);
  v = std::clamp(b0 + m * u, range_v.min, range_v.max);
  return true;
}

}  // namespace

GammaSolution solve_gamma_problem(const GammaProblem& p) {
  GammaSolution s;
  // Is Xi empty? The smallest l over the box is at a corner.
  const GammaSolution corner = best_corner(p);
  if (p.a1 * corner.g1 + p.a2 * corner.g2 > -p.r) {
    s = corner;
    s.xi_empty = true;
    return s;
  }
  // Unconstrained minimiser on the box.
  const double u0 = clamp_target(p.gamma1, p.current_g1);
  const double v0 = clamp_target(p.gamma2, p.current_g2);
  if (p.a1 * u0 + p.a2 * v0 <= -p.r) {
    s.g1 = u0;
    s.g2 = v0;
    return s;
  }
  // Otherwise the constraint is active: minimise along a1 g1 + a2 g2 = -r inside the box,
  // parametrised by the component with the smaller coefficient.
  const bool ok =
      std::abs(p.a2) >= std::abs(p.a1)
          ? minimise_on_active_line(p.a1, p.a2, p.r, p.gamma1, p.gamma2, p.current_g1, p.current_g2, s.g1, s.g2)
          : minimise_on_active_line(p.a2, p.a1, p.r, p.gamma2, p.gamma1, p.current_g2, p.current_g1, s.g2, s.g1);
  if (!ok) return corner;  // only round-off separates the line from the box
  // Round-off on the active line can leave l a hair above -r: then take the feasible corner.
  if (p.a1 * s.g1 + p.a2 * s.g2 > -p.r + 1e-12 * (std::abs(p.a1 * s.g1) + std::abs(p.a2 * s.g2) + p.r)) {
    return corner;
  }
  return s;
}

double jump_chi(const ParameterRange& range, double current) { return clamp_target(range, current); }

double jump_objective(std::span<const ParameterRange> ranges, std::span<const double> kappa) {
  double pi = 0.0;
  for (std::size_t j = 0; j < ranges.size(); ++j) {
    const double d = kappa[j] - ranges[j].target;
    pi += ranges[j].weight * d * d;
  }
  return pi;
}

bool jump_map(const NavigationModel& m, const FieldEvaluation& e, std::span<const double> k, std::span<double> k_plus) {
  GammaProblem gp;
  gp.a1 = e.a1;
  gp.a2 = e.a2;
  gp.r = e.rho_scaled;
  gp.gamma1 = m.k_ranges[0];
  gp.gamma2 = m.k_ranges[1];
  gp.current_g1 = k[0];
  gp.current_g2 = k[1];
  const GammaSolution sol = solve_gamma_problem(gp);
  k_plus[0] = sol.g1;
  k_plus[1] = sol.g2;
  for (std::size_t c = 2; c < m.k_ranges.size(); ++c) k_plus[c] = jump_chi(m.k_ranges[c], k[c]);
  return sol.xi_empty;
}

}  // namespace hybridnav::controller
