#include "controller/navigation_field.hpp"

#include <algorithm>
#include <cmath>

namespace hybridnav::controller {

FieldWorkspace::FieldWorkspace(const NavigationModel& m)
    : p(m.s),
      jac(m.p.jacobian_nnz()),
      grad_a(m.n),
      grad_log_b(m.n),
      fb(m.n),
      g_values(m.g.size()),
      lambda_values(m.lambda.size()),
      h(m.n),
      chi_effective(m.h),
      obstacle_values(m.obstacle_names.size()),
      obstacle_jac(m.obstacles.jacobian_nnz()),
      f_hat(m.n),
      row_distance2(m.s),
      column_dot(m.h),
      column_norm2(m.h),
      eta_direction(m.n),
      log_b_group(m.barrier == BarrierKind::Local ? m.n_groups : 0),
      log_yield_group(m.barrier == BarrierKind::Local ? m.n_groups : 0),
      yield_product(m.barrier == BarrierKind::Local ? m.n_groups : 0),
      group_distance2(m.barrier == BarrierKind::Local ? m.n_groups : 0),
      log_yield_fixed(m.barrier == BarrierKind::Local ? m.n_groups : 0),
      yield_below(m.barrier == BarrierKind::Local ? m.n_groups : 0),
      yield_above(m.barrier == BarrierKind::Local ? m.n_groups : 0),
      yield_next(m.barrier == BarrierKind::Local ? m.n_groups : 0),
      sigma_behind(m.barrier == BarrierKind::Local ? m.n_agents : 0),
      grid(m.barrier == BarrierKind::Local ? m.n_agents : 0) {}

namespace {

// Adds one oriented factor value and its gradient contribution; returns the value used.
inline double use_factor(double value, std::size_t index, FieldEvaluation& e, double& log_b) {
  if (value < e.min_factor) {
    e.min_factor = value;
    e.min_factor_index = index;
  }
  if (!(value > kFactorFloor)) {
    if (!e.collision) {
      e.collision = true;
      e.collision_factor = index;
    }
    value = kFactorFloor;
  }
  log_b += std::log(value);
  return value;
}

// The obstacle factors of the local barrier: log sigma and grad log sigma for every robot.
void local_obstacle_factors(const NavigationModel& m, std::span<const double> x, FieldWorkspace& ws, FieldEvaluation& e,
                            double& log_b, std::span<double> log_b_group) {
  const std::size_t w_count = m.obstacle_names.size();
  if (w_count == 0) return;
  const auto orow = m.obstacles.jacobian_rows();
  const auto ocol = m.obstacles.jacobian_cols();
  std::size_t f = 0;
  for (std::size_t i = 0; i < m.n_agents; ++i) {
    m.obstacles.evaluate(x.subspan(2 * i, 2), ws.obstacle_values, ws.obstacle_jac);
    for (std::size_t w = 0; w < w_count; ++w) {
      const double delta = m.obstacle_delta[i * w_count + w];
      double unused = 0.0;
      const double value = use_factor(m.obstacle_sign[i * w_count + w] * ws.obstacle_values[w], f + w, e, unused);
      const Saturation sat = saturation(value / delta);
      double coef = 0.0;  // d log sigma / d factor
      if (sat.value < 1.0) {
        const double log_sigma = std::log(sat.value);
        log_b += log_sigma;
        if (!log_b_group.empty()) log_b_group[m.robot_group[i]] += log_sigma;
        coef = sat.d1 / (sat.value * delta);
      }
      ws.obstacle_values[w] = coef;
    }
    for (std::size_t z = 0; z < ws.obstacle_jac.size(); ++z) {
      const std::size_t w = orow[z];
      const double coef = ws.obstacle_values[w];
      if (coef != 0.0) ws.grad_log_b[2 * i + ocol[z]] += m.obstacle_sign[i * w_count + w] * ws.obstacle_jac[z] * coef;
    }
    f += w_count;
  }
}

// One pair factor of the local barrier (skipped when at or beyond its delta).
inline void local_pair_factor(const NavigationModel& m, std::span<const double> x, std::size_t i, std::size_t j,
                              std::size_t index, std::span<double> grad_log_b, FieldEvaluation& e, double& log_b,
                              std::span<double> log_b_group) {
  const double dx = x[2 * i] - x[2 * j];
  const double dy = x[2 * i + 1] - x[2 * j + 1];
  const double r = m.radii_m[i] + m.radii_m[j];
  const double raw = dx * dx + dy * dy - r * r;
  const double delta = pair_delta(m, i, j);
  if (raw >= delta) return;
  double unused = 0.0;
  const double c = use_factor(raw, index, e, unused);
  const Saturation sat = saturation(c / delta);
  if (!(sat.value < 1.0)) return;
  const double log_sigma = std::log(sat.value);
  log_b += log_sigma;
  if (!log_b_group.empty()) {
    // The factor touches the groups of i and of j (once when they share one).
    const std::uint32_t gi = m.robot_group[i], gj = m.robot_group[j];
    log_b_group[gi] += log_sigma;
    if (gj != gi) log_b_group[gj] += log_sigma;
  }
  const double w = sat.d1 / (sat.value * delta);
  const double gx = 2.0 * dx * w;
  const double gy = 2.0 * dy * w;
  grad_log_b[2 * i] += gx;
  grad_log_b[2 * i + 1] += gy;
  grad_log_b[2 * j] -= gx;
  grad_log_b[2 * j + 1] -= gy;
}

// The index of pair (i, j), i < j, in the factor enumeration.
inline std::size_t pair_index(const NavigationModel& m, std::size_t i, std::size_t j) {
  const std::size_t n = m.n_agents;
  return n * m.obstacle_names.size() + i * (2 * n - i - 1) / 2 + (j - i - 1);
}

// The squared first-order distance of each target row to its level set, p_r^2 / |grad p_r|^2
// (m^2), into ws.row_distance2 (p and its Jacobian evaluated).
void row_distances2(const NavigationModel& m, FieldWorkspace& ws) {
  const auto jr = m.p.jacobian_rows();
  std::fill(ws.row_distance2.begin(), ws.row_distance2.end(), 0.0);
  for (std::size_t z = 0; z < ws.jac.size(); ++z) ws.row_distance2[jr[z]] += ws.jac[z] * ws.jac[z];
  for (std::size_t r = 0; r < m.s; ++r) ws.row_distance2[r] = ws.p[r] * ws.p[r] / std::max(ws.row_distance2[r], 1e-18);
}

// b per group, the bound on log F of velocity_scaling barrier_bounded: -(the largest 2 log b_G over
// the groups still away from their targets, summed row distance above d0^2); 0 once all have arrived.
double arrival_speed_up_cap(const NavigationModel& m, FieldWorkspace& ws) {
  std::fill(ws.group_distance2.begin(), ws.group_distance2.end(), 0.0);
  for (std::size_t r = 0; r < m.s; ++r) ws.group_distance2[m.row_group[r]] += ws.row_distance2[r];
  const double d0 = m.hybrid.chi_arrival_distance_m;
  double lb_away = -std::numeric_limits<double>::infinity();
  for (std::size_t g = 0; g < m.n_groups; ++g) {
    if (ws.group_distance2[g] > d0 * d0) lb_away = std::max(lb_away, ws.log_b_group[g]);
  }
  return std::isfinite(lb_away) ? std::max(0.0, -2.0 * lb_away) : 0.0;
}

// The slide: along every column c of g whose chi is 0 (a motion along V that does not patrol), chi
// gains kappa tanh(margin g_c . grad log b / |g_c|) / |g_c|: the robots move along V toward larger
// b (d log b / dt >= 0 from it), e.g. followers turning about their leader around an obstacle.
// J g = 0, so l is unchanged.
void add_slide(const NavigationModel& m, std::span<const double> k, FieldWorkspace& ws) {
  std::fill(ws.column_dot.begin(), ws.column_dot.end(), 0.0);
  std::fill(ws.column_norm2.begin(), ws.column_norm2.end(), 0.0);
  for (std::size_t z = 0; z < ws.g_values.size(); ++z) {
    ws.column_dot[m.g_col[z]] += ws.g_values[z] * ws.grad_log_b[m.g_row[z]];
    ws.column_norm2[m.g_col[z]] += ws.g_values[z] * ws.g_values[z];
  }
  for (std::size_t c = 0; c < m.h; ++c) {
    if (k[2 + c] != 0.0 || !(ws.column_norm2[c] > 0.0) || ws.column_dot[c] == 0.0) continue;
    const double norm = std::sqrt(ws.column_norm2[c]);
    ws.chi_effective[c] += m.local_slide * std::tanh(m.local_margin_m * ws.column_dot[c] / norm) / norm;
  }
}

// A robot pair as the patrol yields see it: d = x_i - x_j and its saturated factor sigma (1 at or
// beyond the pair's delta).
struct NearPair {
  double dx, dy, sigma;
};

inline NearPair near_pair(const NavigationModel& m, std::span<const double> x, std::size_t i, std::size_t j) {
  const double dx = x[2 * i] - x[2 * j];
  const double dy = x[2 * i + 1] - x[2 * j + 1];
  const double r = m.radii_m[i] + m.radii_m[j];
  const double delta = pair_delta(m, i, j);
  const double raw = dx * dx + dy * dy - r * r;
  if (raw >= delta) return {dx, dy, 1.0};
  return {dx, dy, saturation(std::max(raw, kFactorFloor) / delta).value};
}

// b per group: log Y_G, the barrier weight of each group's patrol term g chi (instead of b_G^2):
// for a near factor with a robot outside G, patrol_yield of G's patrol velocity; for a pair
// inside G, sigma^2 as in b_G^2. The patrol of the robot that closes a near pair yields; the one
// that opens it does not. ws.h - ws.fb is the patrol velocity (before gamma1).
// fixed_only: only the obstacle factors and the pairs inside a group (the yield release adds the rest).
void local_patrol_yield(const NavigationModel& m, std::span<const double> x, FieldWorkspace& ws, bool fixed_only) {
  std::fill(ws.log_yield_group.begin(), ws.log_yield_group.end(), 0.0);
  std::fill(ws.yield_product.begin(), ws.yield_product.end(), 1.0);
  // Y_G as a running product (one log per group at the end), folded into the log before it underflows.
  const auto multiply = [&](std::uint32_t g, double y) {
    double& q = ws.yield_product[g];
    q *= y;
    if (q < 1e-200) {
      ws.log_yield_group[g] += std::log(q);
      q = 1.0;
    }
  };
  const auto patrol = [&](std::size_t i, double& vx, double& vy) {
    vx = ws.h[2 * i] - ws.fb[2 * i];
    vy = ws.h[2 * i + 1] - ws.fb[2 * i + 1];
  };
  const std::size_t w_count = m.obstacle_names.size();
  if (w_count > 0) {
    const auto orow = m.obstacles.jacobian_rows();
    const auto ocol = m.obstacles.jacobian_cols();
    for (std::size_t i = 0; i < m.n_agents; ++i) {
      m.obstacles.evaluate(x.subspan(2 * i, 2), ws.obstacle_values, ws.obstacle_jac);
      double vx = 0.0, vy = 0.0;
      patrol(i, vx, vy);
      for (std::size_t w = 0; w < w_count; ++w) {
        const double sign = m.obstacle_sign[i * w_count + w];
        const double value = std::max(sign * ws.obstacle_values[w], kFactorFloor);
        const double sigma = saturation(value / m.obstacle_delta[i * w_count + w]).value;
        if (!(sigma < 1.0)) continue;
        double gx = 0.0, gy = 0.0;
        for (std::size_t z = 0; z < ws.obstacle_jac.size(); ++z) {
          if (orow[z] != w) continue;
          (ocol[z] == 0 ? gx : gy) += sign * ws.obstacle_jac[z];
        }
        multiply(m.robot_group[i], patrol_yield(sigma, gx, gy, vx, vy));
      }
    }
  }
  ws.grid.for_each_candidate_pair([&](std::size_t i, std::size_t j) {
    const auto [dx, dy, sigma] = near_pair(m, x, i, j);
    if (!(sigma < 1.0)) return;
    const std::uint32_t gi = m.robot_group[i], gj = m.robot_group[j];
    if (gi == gj) {
      multiply(gi, sigma * sigma);
      return;
    }
    if (fixed_only) return;
    double vx = 0.0, vy = 0.0;
    patrol(i, vx, vy);
    multiply(gi, patrol_yield(sigma, dx, dy, vx, vy));
    patrol(j, vx, vy);
    multiply(gj, patrol_yield(sigma, -dx, -dy, vx, vy));
  });
  for (std::size_t g = 0; g < ws.yield_product.size(); ++g) {
    if (ws.yield_product[g] != 1.0) ws.log_yield_group[g] += std::log(ws.yield_product[g]);
  }
}

// b per group with the yield release: log Y_G from the fixed part (obstacle factors, pairs inside a
// group) and, for each pair (i in G, j in H != G), release_yield of i's closing rate less j's opening
// rate credited at exp(credit_log[H]) (credit_log empty: no credit), into out_log.
void release_pass(const NavigationModel& m, std::span<const double> x, FieldWorkspace& ws,
                  std::span<const double> credit_log, std::span<double> out_log) {
  std::copy(ws.log_yield_fixed.begin(), ws.log_yield_fixed.end(), out_log.begin());
  const double arrived2 = std::pow(kReleaseArrivalFraction * m.hybrid.chi_arrival_distance_m, 2);
  ws.grid.for_each_candidate_pair([&](std::size_t i, std::size_t j) {
    const std::uint32_t gi = m.robot_group[i], gj = m.robot_group[j];
    if (gi == gj) return;
    const auto [dx, dy, sigma] = near_pair(m, x, i, j);
    if (!(sigma < 1.0)) return;
    const double vix = ws.h[2 * i] - ws.fb[2 * i], viy = ws.h[2 * i + 1] - ws.fb[2 * i + 1];
    const double vjx = ws.h[2 * j] - ws.fb[2 * j], vjy = ws.h[2 * j + 1] - ws.fb[2 * j + 1];
    const double dot_i = dx * vix + dy * viy;     // < 0: i's patrol closes the pair
    const double dot_j = -(dx * vjx + dy * vjy);  // < 0: j's patrol closes it
    const double d = std::hypot(dx, dy);
    // Robot self closes on other: other's opening is credited at its yield, times
    // min(1, sigma / sigma_behind(self)), so that a robot whose gap ahead is tighter than the one
    // behind it still slows and the gaps even out.
    const auto yield = [&](std::size_t self, double dot_self, double dot_other, double v_norm, std::uint32_t g_other) {
      if (!(dot_self < 0.0) || !(v_norm > 0.0) || !(d > 0.0)) return 1.0;
      const double share = std::min(1.0, sigma / ws.sigma_behind[self]);
      const bool arrived =
          ws.group_distance2[m.robot_group[self]] <= arrived2 && ws.group_distance2[g_other] <= arrived2;
      const double credit =
          credit_log.empty() || !arrived ? 0.0 : share * std::exp(credit_log[g_other]) * std::max(dot_other, 0.0);
      return release_yield(sigma, std::max(-dot_self - credit, 0.0) / (d * v_norm));
    };
    const double yi = yield(i, dot_i, dot_j, std::hypot(vix, viy), gj);
    const double yj = yield(j, dot_j, dot_i, std::hypot(vjx, vjy), gi);
    if (yi != 1.0) out_log[gi] += std::log(yi);
    if (yj != 1.0) out_log[gj] += std::log(yj);
  });
}

// b per group with the yield release: Y = Phi(Y), Phi_G(Y) the product of G's yields with each
// neighbour's opening credited at its own Y. Phi is non-decreasing, so {Y <= Phi(Y)} is closed under
// max and has a greatest point; every Y in it keeps each near pair's net closing rate below
// sigma |grad h| |v| (docs/controller.md). From below (Phi(0), the yield without credit, then
// Phi of it) every iterate lies in the set; from above (Y = 1) the iterates decrease to the greatest
// point and are used once one lies in the set (a ring moving as a whole: at once).
void release_yield_group(const NavigationModel& m, std::span<const double> x, FieldWorkspace& ws) {
  const std::size_t G = m.n_groups;
  // Which groups have arrived (summed row distance^2 per group; the row distances may not be filled yet).
  if (m.hybrid.chi_scaling != ChiScaling::ArriveThenPatrol) row_distances2(m, ws);
  std::fill(ws.group_distance2.begin(), ws.group_distance2.end(), 0.0);
  for (std::size_t r = 0; r < m.s; ++r) ws.group_distance2[m.row_group[r]] += ws.row_distance2[r];
  // sigma_behind: for each robot the least sigma of the near pairs whose other robot's patrol closes on it.
  std::fill(ws.sigma_behind.begin(), ws.sigma_behind.end(), 1.0);
  ws.grid.for_each_candidate_pair([&](std::size_t i, std::size_t j) {
    if (m.robot_group[i] == m.robot_group[j]) return;
    const auto [dx, dy, sigma] = near_pair(m, x, i, j);
    if (!(sigma < 1.0)) return;
    const double dot_i = dx * (ws.h[2 * i] - ws.fb[2 * i]) + dy * (ws.h[2 * i + 1] - ws.fb[2 * i + 1]);
    const double dot_j = -(dx * (ws.h[2 * j] - ws.fb[2 * j]) + dy * (ws.h[2 * j + 1] - ws.fb[2 * j + 1]));
    if (dot_i < 0.0) ws.sigma_behind[j] = std::min(ws.sigma_behind[j], sigma);
    if (dot_j < 0.0) ws.sigma_behind[i] = std::min(ws.sigma_behind[i], sigma);
  });
  std::span<double> below(ws.yield_below), above(ws.yield_above), next(ws.yield_next);
  release_pass(m, x, ws, {}, below);
  for (int pass = 0; pass < kYieldReleasePasses; ++pass) {
    release_pass(m, x, ws, below, next);
    const bool same = std::equal(next.begin(), next.end(), below.begin());
    std::copy(next.begin(), next.end(), below.begin());
    if (same) break;
  }
  std::fill(above.begin(), above.end(), 0.0);
  bool in_set = false;
  for (int pass = 0; pass <= kYieldReleasePasses && !in_set; ++pass) {
    release_pass(m, x, ws, above, next);
    in_set = true;
    for (std::size_t g = 0; g < G; ++g) in_set = in_set && above[g] <= next[g];
    if (!in_set) std::copy(next.begin(), next.end(), above.begin());
  }
  const std::span<const double> chosen = in_set ? std::span<const double>(above) : std::span<const double>(below);
  std::copy(chosen.begin(), chosen.end(), ws.log_yield_group.begin());
}

// b per group: log Y_G with the yield release or without (local_patrol_yield).
void patrol_yield_group(const NavigationModel& m, std::span<const double> x, FieldWorkspace& ws) {
  if (!m.local_yield_release) {
    local_patrol_yield(m, x, ws, false);
    return;
  }
  local_patrol_yield(m, x, ws, true);
  std::copy(ws.log_yield_group.begin(), ws.log_yield_group.end(), ws.log_yield_fixed.begin());
  release_yield_group(m, x, ws);
}

// The local barrier's field, group by group: block G of f is (23) with b replaced by b_G, the
// product of the saturated factors that touch G, f_G = gamma1 b_G^2 h_G - gamma2 a grad_G(a / b_G)
// (grad_G log b_G is block G of grad log b: the factors that do not touch G do not depend on its
// robots). l = gamma1 (-2 sum_G b_G^2 p_G'Lambda_G p_G) + gamma2 (-a sum_G grad_G a . d_G / b_G).
void local_group_field(const NavigationModel& m, std::span<const double> k, double a, double plp, double log_b,
                       FieldWorkspace& ws, FieldEvaluation& e) {
  const double g1 = k[0];
  const double g2 = k[1];
  const double log_g1 = std::log(g1);
  const double log_g2 = std::log(g2);
  // The largest and least log b_G decide the common scales.
  double lb_max = -std::numeric_limits<double>::infinity(), lb_min = std::numeric_limits<double>::infinity();
  for (double v : ws.log_b_group) {
    lb_max = std::max(lb_max, v);
    lb_min = std::min(lb_min, v);
  }
  double ly_max = -std::numeric_limits<double>::infinity();
  for (double v : ws.log_yield_group) ly_max = std::max(ly_max, v);
  const bool yield = m.h > 0;
  const double u1 = log_g1 + (yield ? std::max(2.0 * lb_max, ly_max) : 2.0 * lb_max);
  const double u2 = log_g2 - lb_min;
  e.log_gamma1_b2 = u1;
  e.log_barrier_scale = u2;
  const double S = a > 0.0 ? std::max(u1, u2) : u1;
  double grad_a_dot_d_scaled = 0.0;  // sum_G grad_G a . d_G / b_G, times exp(-M)
  const double M = std::max({2.0 * lb_max, -lb_min, m.log_b_min});
  const double kappa = m.local_swirl;
  // The weights of a robot whose factors are all saturated (log b_G = log Y_G = 0), computed once.
  const double c1_free = std::exp(log_g1 - S);
  const double c2_free = a > 0.0 ? std::exp(log_g2 - S) : 0.0;
  const double w2_free = std::exp(-M);
  for (std::size_t i = 0; i < m.n_agents; ++i) {
    const double lb = ws.log_b_group[m.robot_group[i]];
    const double ly = yield ? ws.log_yield_group[m.robot_group[i]] : 0.0;
    const bool free = lb == 0.0;
    const double c1 = free ? c1_free : std::exp(log_g1 + 2.0 * lb - S);
    const double c2 = a > 0.0 ? (free ? c2_free : std::exp(log_g2 - lb - S)) : 0.0;
    const double w2 = free ? w2_free : std::exp(-lb - M);
    const double cp = yield ? (ly == 0.0 ? c1_free : std::exp(log_g1 + ly - S)) : c1;
    const double dx = ws.grad_a[2 * i] - a * ws.grad_log_b[2 * i];
    const double dy = ws.grad_a[2 * i + 1] - a * ws.grad_log_b[2 * i + 1];
    ws.eta_direction[2 * i] = dx - kappa * dy;  // (I + kappa R) b eta
    ws.eta_direction[2 * i + 1] = dy + kappa * dx;
    for (std::size_t q = 2 * i; q < 2 * i + 2; ++q) {
      const double d = ws.eta_direction[q];
      grad_a_dot_d_scaled += ws.grad_a[q] * d * w2;
      ws.f_hat[q] = yield ? c1 * ws.fb[q] + cp * (ws.h[q] - ws.fb[q]) - c2 * a * d : c1 * ws.h[q] - c2 * a * d;
    }
  }
  e.f_log_scale = S;
  e.log_b = log_b;
  // p'Lambda p weighted by b_G^2 of each row's group (Lambda is block diagonal by group).
  double plp_weighted = 0.0;
  for (std::size_t z = 0; z < ws.lambda_values.size(); ++z) {
    const std::uint32_t row = m.lambda_row[z];
    const double lb = ws.log_b_group[m.row_group[row]];
    plp_weighted += std::exp(2.0 * lb - M) * ws.p[row] * ws.lambda_values[z] * ws.p[m.lambda_col[z]];
  }
  e.l_log_scale = M;
  e.a1 = -2.0 * plp_weighted;
  e.a2 = -a * grad_a_dot_d_scaled;
  e.rho_scaled = 0.5 * m.k_ranges[0].min * std::exp(m.log_b_min - M) * plp;
}

// log(-l / V) at k, NaN where l >= 0 or V = 0 (FieldEvaluation::log_v_decay_rate).
void set_decay_rate(FieldEvaluation& e, std::span<const double> k) {
  const double l_scaled = k[0] * e.a1 + k[1] * e.a2;
  e.log_v_decay_rate = l_scaled < 0.0 && e.V > 0.0 ? e.l_log_scale + std::log(-l_scaled) - std::log(e.V)
                                                   : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

double local_barrier_all_pairs(const NavigationModel& m, std::span<const double> x, std::span<double> grad_log_b) {
  FieldWorkspace ws(m);
  FieldEvaluation e;
  double log_b = 0.0;
  local_obstacle_factors(m, x, ws, e, log_b, {});
  for (std::size_t i = 0; i < m.n_agents; ++i) {
    for (std::size_t j = i + 1; j < m.n_agents; ++j) {
      local_pair_factor(m, x, i, j, pair_index(m, i, j), ws.grad_log_b, e, log_b, {});
    }
  }
  std::copy(ws.grad_log_b.begin(), ws.grad_log_b.end(), grad_log_b.begin());
  return log_b;
}

FieldEvaluation evaluate_field(const NavigationModel& m, std::span<const double> x, std::span<const double> k,
                               FieldWorkspace& ws) {
  FieldEvaluation e;
  const std::size_t n = m.n;
  // Targets: p, J, a = |p|^2, grad a = 2 J^T p.
  m.p.evaluate(x, ws.p, ws.jac);
  double a = 0.0;
  for (std::size_t r = 0; r < m.s; ++r) a += ws.p[r] * ws.p[r];
  e.V = a;
  std::fill(ws.grad_a.begin(), ws.grad_a.end(), 0.0);
  const auto jr = m.p.jacobian_rows();
  const auto jc = m.p.jacobian_cols();
  for (std::size_t z = 0; z < ws.jac.size(); ++z) ws.grad_a[jc[z]] += 2.0 * ws.jac[z] * ws.p[jr[z]];

  // Barrier: log b = sum log(factor), grad log b = sum grad(factor) / factor.
  std::fill(ws.grad_log_b.begin(), ws.grad_log_b.end(), 0.0);
  double log_b = 0.0;
  std::size_t f = 0;
  const std::size_t w_count = m.obstacle_names.size();
  if (m.barrier == BarrierKind::Local) {
    // b per group is summed only when the model uses it (grouped_barrier).
    const std::span<double> log_b_group = m.grouped_barrier ? std::span<double>(ws.log_b_group) : std::span<double>();
    std::fill(log_b_group.begin(), log_b_group.end(), 0.0);
    local_obstacle_factors(m, x, ws, e, log_b, log_b_group);
    ws.grid.build(x, m.local_cutoff_m);
    ws.grid.for_each_candidate_pair([&](std::size_t i, std::size_t j) {
      local_pair_factor(m, x, i, j, pair_index(m, i, j), ws.grad_log_b, e, log_b, log_b_group);
    });
  } else if (w_count > 0) {
    const auto orow = m.obstacles.jacobian_rows();
    const auto ocol = m.obstacles.jacobian_cols();
    for (std::size_t i = 0; i < m.n_agents; ++i) {
      m.obstacles.evaluate(x.subspan(2 * i, 2), ws.obstacle_values, ws.obstacle_jac);
      for (std::size_t w = 0; w < w_count; ++w) {
        ws.obstacle_values[w] = use_factor(m.obstacle_sign[i * w_count + w] * ws.obstacle_values[w], f + w, e, log_b);
      }
      for (std::size_t z = 0; z < ws.obstacle_jac.size(); ++z) {
        const std::size_t w = orow[z];
        const double sign = m.obstacle_sign[i * w_count + w];
        ws.grad_log_b[2 * i + ocol[z]] += sign * ws.obstacle_jac[z] / ws.obstacle_values[w];
      }
      f += w_count;
    }
  }
  for (std::size_t i = 0; i < m.n_agents && m.barrier == BarrierKind::Product; ++i) {
    for (std::size_t j = i + 1; j < m.n_agents; ++j, ++f) {
      const double dx = x[2 * i] - x[2 * j];
      const double dy = x[2 * i + 1] - x[2 * j + 1];
      const double r = m.radii_m[i] + m.radii_m[j];
      const double c = use_factor(dx * dx + dy * dy - r * r, f, e, log_b);
      const double gx = 2.0 * dx / c;
      const double gy = 2.0 * dy / c;
      ws.grad_log_b[2 * i] += gx;
      ws.grad_log_b[2 * i + 1] += gy;
      ws.grad_log_b[2 * j] -= gx;
      ws.grad_log_b[2 * j + 1] -= gy;
    }
  }
  e.log_b = log_b;

  // h = f_b + g chi.
  m.f_b.evaluate(x, ws.fb);
  std::copy(ws.fb.begin(), ws.fb.end(), ws.h.begin());
  if (m.h > 0) {
    m.g.evaluate(x, ws.g_values);
    if (m.hybrid.chi_scaling == ChiScaling::UnitSpeed || m.hybrid.chi_scaling == ChiScaling::ArriveThenPatrol) {
      std::fill(ws.chi_effective.begin(), ws.chi_effective.end(), 0.0);
      for (std::size_t z = 0; z < ws.g_values.size(); ++z)
        ws.chi_effective[m.g_col[z]] += ws.g_values[z] * ws.g_values[z];
      for (std::size_t c = 0; c < m.h; ++c) {
        ws.chi_effective[c] = k[2 + c] / std::max(std::sqrt(ws.chi_effective[c]), 1e-9);
      }
      if (m.hybrid.chi_scaling == ChiScaling::ArriveThenPatrol) {
        row_distances2(m, ws);
        const double d0 = m.hybrid.chi_arrival_distance_m;
        for (std::size_t c = 0; c < m.h; ++c) {
          double D = 0.0;
          for (std::uint32_t q = m.column_row_offsets[c]; q < m.column_row_offsets[c + 1]; ++q)
            D += ws.row_distance2[m.column_rows[q]];
          ws.chi_effective[c] /= 1.0 + D / (d0 * d0);
        }
      }
    } else {
      for (std::size_t c = 0; c < m.h; ++c) ws.chi_effective[c] = k[2 + c];
    }
    if (m.barrier == BarrierKind::Local && m.local_slide > 0.0) add_slide(m, k, ws);
    for (std::size_t z = 0; z < ws.g_values.size(); ++z)
      ws.h[m.g_row[z]] += ws.g_values[z] * ws.chi_effective[m.g_col[z]];
  }

  // p^T Lambda p.
  m.lambda.evaluate(x, ws.lambda_values);
  double plp = 0.0;
  for (std::size_t z = 0; z < ws.lambda_values.size(); ++z) {
    plp += ws.p[m.lambda_row[z]] * ws.lambda_values[z] * ws.p[m.lambda_col[z]];
  }
  e.p_lambda_p = plp;

  if (m.barrier == BarrierKind::Local && m.grouped_barrier && ws.log_b_group.size() == m.n_groups && m.n_groups > 0) {
    if (m.h > 0) patrol_yield_group(m, x, ws);
    local_group_field(m, k, a, plp, log_b, ws, e);
    // arrive_then_patrol has filled the row distances already.
    if (!(m.h > 0 && m.hybrid.chi_scaling == ChiScaling::ArriveThenPatrol)) row_distances2(m, ws);
    e.speed_up_cap = arrival_speed_up_cap(m, ws);
    set_decay_rate(e, k);
    return e;
  }

  // f = gamma1 b^2 h - gamma2 a eta, eta = (grad a - a grad log b) / b, scaled by exp(S).
  const double g1 = k[0];
  const double g2 = k[1];
  const double u1 = std::log(g1) + 2.0 * log_b;
  const double u2 = std::log(g2) - log_b;
  e.log_gamma1_b2 = u1;
  e.log_barrier_scale = u2;
  const double S = a > 0.0 ? std::max(u1, u2) : u1;
  const double c1 = std::exp(u1 - S);
  const double c2 = a > 0.0 ? std::exp(u2 - S) : 0.0;
  double grad_a_dot_d = 0.0;  // grad a . (grad a - a grad log b)
  if (m.barrier == BarrierKind::Local && m.local_swirl != 0.0) {
    // The swirl: (I + kappa R) in each robot's block.
    for (std::size_t i = 0; i + 1 < n; i += 2) {
      const double dx = ws.grad_a[i] - a * ws.grad_log_b[i];
      const double dy = ws.grad_a[i + 1] - a * ws.grad_log_b[i + 1];
      ws.eta_direction[i] = dx - m.local_swirl * dy;
      ws.eta_direction[i + 1] = dy + m.local_swirl * dx;
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) ws.eta_direction[i] = ws.grad_a[i] - a * ws.grad_log_b[i];
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double d = ws.eta_direction[i];
    grad_a_dot_d += ws.grad_a[i] * d;
    ws.f_hat[i] = c1 * ws.h[i] - c2 * a * d;
  }
  e.f_log_scale = S;

  // l = gamma1 (-2 b^2 p'Lp) + gamma2 (-a grad a . d / b);  rho = 1/2 gamma1_min b_min p'Lp.
  const double M = std::max({2.0 * log_b, -log_b, m.log_b_min});
  e.l_log_scale = M;
  e.a1 = -2.0 * std::exp(2.0 * log_b - M) * plp;
  e.a2 = -a * std::exp(-log_b - M) * grad_a_dot_d;
  e.rho_scaled = 0.5 * m.k_ranges[0].min * std::exp(m.log_b_min - M) * plp;
  set_decay_rate(e, k);
  return e;
}

void field_velocity(const FieldEvaluation& e, const FieldWorkspace& ws, std::span<double> f, double max_abs) {
  const double scale = std::exp(std::min(e.f_log_scale, 700.0));
  for (std::size_t i = 0; i < ws.f_hat.size(); ++i) {
    const double v = ws.f_hat[i] * scale;
    f[i] = std::clamp(v, -max_abs, max_abs);
  }
}

double barrier_potential(const NavigationModel& m, std::span<const double> x, FieldWorkspace& ws,
                         std::span<double> eta) {
  std::vector<double> k(m.k_ranges.size(), 0.0);
  k[0] = 1.0;
  k[1] = 1.0;
  const FieldEvaluation e = evaluate_field(m, x, k, ws);
  const double inv_b = std::exp(-e.log_b);
  for (std::size_t i = 0; i < m.n; ++i) eta[i] = ws.eta_direction[i] * inv_b;
  return e.V * inv_b;
}

double scaled_l(const FieldEvaluation& e, std::span<const double> k) { return k[0] * e.a1 + k[1] * e.a2; }

double jump_margin(const NavigationModel& m, const FieldEvaluation& e, std::span<const double> k) {
  return scaled_l(e, k) + m.hybrid.mu * e.rho_scaled;
}

bool in_jump_set(const NavigationModel& m, const FieldEvaluation& e, std::span<const double> k) {
  if (e.V <= m.hybrid.jump_v_tolerance) return false;
  const double margin = jump_margin(m, e, k);
  const double size = std::abs(k[0] * e.a1) + std::abs(k[1] * e.a2) + m.hybrid.mu * std::abs(e.rho_scaled);
  return margin >= 1e-9 * size && size > 0.0;
}

}  // namespace hybridnav::controller
