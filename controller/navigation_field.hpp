#pragma once
// The vector field f(x, k) (23), the barrier b and eta = grad(a / b) (20), V and rho (24) and
// l = grad V . f (7), evaluated in log-scaled form so that no quantity overflows or underflows.

#include "controller/local_barrier.hpp"
#include "controller/navigation_model.hpp"

#include <limits>
#include <span>
#include <vector>

namespace hybridnav::controller {

/// Scratch buffers for one evaluation; sized once per model, reused every tick.
struct FieldWorkspace {
  explicit FieldWorkspace(const NavigationModel& model);
  std::vector<double> p, jac, grad_a, grad_log_b, fb, g_values, lambda_values, h, chi_effective, obstacle_values,
      obstacle_jac, f_hat;
  std::vector<double> row_distance2;             ///< ArriveThenPatrol: p_r^2 / |grad p_r|^2 per target row (m^2)
  std::vector<double> column_dot, column_norm2;  ///< the slide: g_c . grad log b and |g_c|^2 per column
  std::vector<double>
      eta_direction;  ///< (I + kappa R)(grad a - a grad log b) = (I + kappa R) b eta; kappa: the swirl (0: b eta)
  std::vector<double> log_b_group;      ///< local barrier: log b_G of each robot group
  std::vector<double> log_yield_group;  ///< b per group: log Y_G, the barrier weight of G's patrol term
  std::vector<double> yield_product;    ///< b per group: Y_G's running product (scratch)
  std::vector<double> group_distance2;  ///< b per group: summed p_r^2 / |grad p_r|^2 of each group's rows (m^2)
  /// b per group with the yield release: the fixed part of log Y_G, and Y_G of the iterations
  std::vector<double> log_yield_fixed, yield_below, yield_above, yield_next;
  std::vector<double> sigma_behind;  ///< yield release: per robot, the least sigma of the pairs closing on it
  NeighborGrid grid;                 ///< local barrier: the near pairs, rebuilt every evaluation
};

/// The results of one evaluation at (x, k). Scaled quantities are mantissas of e^scale.
struct FieldEvaluation {
  bool collision{false};            ///< some barrier factor <= 0 at x (clamped to factor_floor)
  std::size_t collision_factor{0};  ///< the first such factor
  double min_factor{std::numeric_limits<double>::infinity()};  ///< smallest oriented factor
  std::size_t min_factor_index{0};
  double V{0.0};              ///< V = a = |p|^2
  double log_b{0.0};          ///< log b (b > 0 in free space)
  double p_lambda_p{0.0};     ///< p^T Lambda p
  double f_log_scale{0.0};    ///< f = exp(f_log_scale) * workspace.f_hat (m/s)
  double log_gamma1_b2{0.0};  ///< log(gamma1 b^2): the scale of the patrol/formation term
  /// b per group: -(the largest 2 log b_G over the groups not yet within chi_arrival_distance_m of
  /// their targets), 0 once all have arrived; the bound on log F of velocity_scaling barrier_bounded.
  double speed_up_cap{0.0};
  double log_barrier_scale{0.0};  ///< log(gamma2 / b): the scale of the collision term
  /// log(-l / V) (log 1/s): V's relative decay rate along f at the evaluated k; NaN where l >= 0
  /// or V = 0 (the bound on log F of velocity_scaling rate_bounded).
  double log_v_decay_rate{std::numeric_limits<double>::quiet_NaN()};
  /// l = grad V . f = exp(l_log_scale) (gamma1 a1 + gamma2 a2), rho = exp(l_log_scale) rho_scaled.
  double l_log_scale{0.0};
  double a1{0.0};
  double a2{0.0};
  double rho_scaled{0.0};
};

/// Oriented barrier factors at or below this value are treated as this value (m^2 or the
/// obstacle polynomial's unit): a measured state inside an obstacle is pushed out, never NaN.
inline constexpr double kFactorFloor = 1e-12;

/// Evaluates everything at (x, k); x = (x1, y1, ..., xN, yN) (m), k = (gamma1, gamma2, chi...).
/// Leaves f / exp(f_log_scale) in workspace.f_hat. Never allocates.
FieldEvaluation evaluate_field(const NavigationModel& model, std::span<const double> x, std::span<const double> k,
                               FieldWorkspace& workspace);

/// Local barrier, reference evaluation over all N (N - 1) / 2 pairs (O(N^2), for tests): writes
/// grad log b (n entries) and returns log b. evaluate_field finds the same near pairs on a grid.
double local_barrier_all_pairs(const NavigationModel& model, std::span<const double> x, std::span<double> grad_log_b);

/// The collision potential r = a / b (19) at x and eta = grad r (20), in plain doubles (for
/// states where b is representable; with the swirl, (I + kappa R) grad r). Returns r.
double barrier_potential(const NavigationModel& model, std::span<const double> x, FieldWorkspace& workspace,
                         std::span<double> eta);

/// f(x, k) in plain doubles (m/s), each component clamped to +-max_abs if the scale overflows.
void field_velocity(const FieldEvaluation& eval, const FieldWorkspace& workspace, std::span<double> f,
                    double max_abs = 1e300);

/// l(x, k) / exp(l_log_scale): its sign is the sign of l.
double scaled_l(const FieldEvaluation& eval, std::span<const double> k);

/// The flow-set margin (l + mu rho) / exp(l_log_scale): (x, k) is in D when it is >= 0.
double jump_margin(const NavigationModel& model, const FieldEvaluation& eval, std::span<const double> k);

/// True when (x, k) is in the jump set D beyond round-off: V above the tolerance and the margin
/// positive by more than a relative 1e-9 of the terms that form it.
bool in_jump_set(const NavigationModel& model, const FieldEvaluation& eval, std::span<const double> k);

}  // namespace hybridnav::controller
