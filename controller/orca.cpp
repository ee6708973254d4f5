#include "controller/orca.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hybridnav::controller {

namespace {

// Velocities are O(0.1 m/s): below this (m/s, or for unit-vector products, dimensionless) a
// violation is round-off and two lines count as parallel.
constexpr double kLpEpsilon = 1e-12;

OrcaVec2 operator+(OrcaVec2 a, OrcaVec2 b) { return {a.x + b.x, a.y + b.y}; }
OrcaVec2 operator-(OrcaVec2 a, OrcaVec2 b) { return {a.x - b.x, a.y - b.y}; }
OrcaVec2 operator*(OrcaVec2 a, double s) { return {a.x * s, a.y * s}; }
double dot(OrcaVec2 a, OrcaVec2 b) { return a.x * b.x + a.y * b.y; }
double norm_sq(OrcaVec2 a) { return dot(a, a); }

// The line's direction: its normal turned by +90 degrees.
OrcaVec2 direction_of(const OrcaLine& line) { return {-line.normal.y, line.normal.x}; }

// Signed distance of v into the half-plane (>= 0 inside), for a unit normal.
double margin(const OrcaLine& line, OrcaVec2 v) { return dot(line.normal, v - line.point); }

// What the 2-D LP optimizes: the point closest to target, or the largest target . v (target a
// unit vector).
enum class Objective { Closest, Direction };

// The 1-D LP on lines[k]: the best point of the line inside the disc and the half-planes of
// lines[0..k). Writes result and returns true when that set is not empty. In Direction mode a tie
// (the line perpendicular to target) keeps the point of the line nearest the current result.
bool solve_on_line(std::span<const OrcaLine> lines, std::size_t k, double v_max, OrcaVec2 target, Objective objective,
                   OrcaVec2& result) {
  const OrcaLine& line = lines[k];
  const OrcaVec2 d = direction_of(line);
  // |point + t d|^2 <= v_max^2.
  const double pd = dot(line.point, d);
  const double disc = pd * pd + v_max * v_max - norm_sq(line.point);
  if (disc < -kLpEpsilon * kLpEpsilon) return false;
  const double root = std::sqrt(std::max(disc, 0.0));
  double t_min = -pd - root;
  double t_max = -pd + root;
  for (std::size_t j = 0; j < k; ++j) {
    // normal_j . (point + t d - point_j) >= 0  <=>  t den >= num.
    const double den = dot(lines[j].normal, d);
    const double num = dot(lines[j].normal, lines[j].point - line.point);
    if (std::abs(den) <= kLpEpsilon) {
      if (num > kLpEpsilon) return false;  // parallel, and this line lies outside line j
      continue;
    }
    const double bound = num / den;
    if (den > 0.0) {
      t_min = std::max(t_min, bound);
    } else {
      t_max = std::min(t_max, bound);
    }
    if (t_min > t_max) return false;
  }
  double t = 0.0;
  if (objective == Objective::Closest) {
    t = std::clamp(dot(target - line.point, d), t_min, t_max);
  } else {
    const double slope = dot(target, d);
    if (slope > kLpEpsilon) {
      t = t_max;
    } else if (slope < -kLpEpsilon) {
      t = t_min;
    } else {
      t = std::clamp(dot(result - line.point, d), t_min, t_max);
    }
  }
  result = line.point + d * t;
  return true;
}

// The incremental 2-D LP (see solve_velocity_lp_prefix); Direction mode maximizes target . v.
std::size_t solve_2d(std::span<const OrcaLine> lines, double v_max, OrcaVec2 target, Objective objective,
                     OrcaVec2& result) {
  if (objective == Objective::Direction) {
    result = target * v_max;
  } else {
    const double n2 = norm_sq(target);
    result = n2 > v_max * v_max ? target * (v_max / std::sqrt(n2)) : target;
  }
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (margin(lines[k], result) >= -kLpEpsilon) continue;
    // The optimum moves onto line k (a convex objective: the new optimum lies on the boundary).
    if (!solve_on_line(lines, k, v_max, target, objective, result)) return k;
  }
  return lines.size();
}

}  // namespace

OrcaWorkspace::OrcaWorkspace(std::size_t robots, std::size_t obstacles)
    : robots_(robots),
      obstacles_(obstacles),
      order_(robots),
      rank_(robots),
      neighbors_(robots),
      lines_(obstacles + robots),
      scratch_(obstacles + robots) {}

OrcaLine orca_pair_line(OrcaVec2 p, double r, OrcaVec2 velocity_i, OrcaVec2 velocity_j, double time_horizon_s,
                        double period_s, bool& colliding) {
  const OrcaVec2 v = velocity_i - velocity_j;
  const double dist_sq = norm_sq(p);
  OrcaVec2 closest;  // the boundary point of VO nearest v
  OrcaVec2 normal;   // VO's outward normal there
  if (dist_sq > r * r) {
    colliding = false;
    const double inv_tau = 1.0 / time_horizon_s;
    const OrcaVec2 c = p * inv_tau;  // centre of the cut-off disc
    const double rc = r * inv_tau;   // its radius
    const double dist = std::sqrt(dist_sq);
    const OrcaVec2 ph = p * (1.0 / dist);
    const double sin_a = r / dist;  // the legs' half-angle alpha about p
    const double cos_a = std::sqrt(dist_sq - r * r) / dist;
    // Left leg: p turned by +alpha, outward normal the leg turned by +90 degrees; right leg mirrored.
    const OrcaVec2 leg_left{cos_a * ph.x - sin_a * ph.y, sin_a * ph.x + cos_a * ph.y};
    const OrcaVec2 leg_right{cos_a * ph.x + sin_a * ph.y, -sin_a * ph.x + cos_a * ph.y};
    const OrcaVec2 out_left{-leg_left.y, leg_left.x};
    const OrcaVec2 out_right{leg_right.y, -leg_right.x};
    // The boundary is two rays, from the tangent points (c . leg) leg outwards, and the arc of the
    // cut-off circle between them facing the origin: e . (-ph) >= sin_a for its unit directions e.
    // VO is convex, so the nearest boundary point (inside or outside) is the nearest over the pieces.
    double best = std::numeric_limits<double>::infinity();
    const OrcaVec2 legs[2] = {leg_left, leg_right};
    const OrcaVec2 outs[2] = {out_left, out_right};
    for (int k = 0; k < 2; ++k) {
      const OrcaVec2 start = legs[k] * dot(c, legs[k]);
      const OrcaVec2 q = start + legs[k] * std::max(0.0, dot(v - start, legs[k]));
      const double d2 = norm_sq(v - q);
      if (d2 < best) {  // ties keep the left leg
        best = d2;
        closest = q;
        normal = outs[k];
      }
    }
    const OrcaVec2 w = v - c;
    const double lw = std::sqrt(norm_sq(w));
    if (lw > 0.0 && -dot(w, ph) >= lw * sin_a) {
      const double d2 = (lw - rc) * (lw - rc);
      if (d2 < best) {
        const OrcaVec2 e = w * (1.0 / lw);
        closest = c + e * rc;
        normal = e;
      }
    }
  } else {
    // Overlapping: leave the disc D(p / T, r / T) of the relative velocities that keep the pair
    // overlapping after one period, along its outward normal at v.
    colliding = true;
    const double inv_t = 1.0 / period_s;
    const OrcaVec2 c = p * inv_t;
    const OrcaVec2 w = v - c;
    const double lw = std::sqrt(norm_sq(w));
    if (lw > 0.0) {
      normal = w * (1.0 / lw);
    } else if (dist_sq > 0.0) {
      normal = p * (-1.0 / std::sqrt(dist_sq));  // move apart
    } else {
      normal = {-1.0, 0.0};  // coincident robots at equal velocities: an arbitrary fixed direction
    }
    closest = c + normal * (r * inv_t);
  }
  const OrcaVec2 u = closest - v;
  return OrcaLine{velocity_i + u * 0.5, normal};
}

bool orca_obstacle_line(double value, OrcaVec2 gradient, double radius_m, double obstacle_time_horizon_s,
                        OrcaLine& line) {
  const double g = std::sqrt(norm_sq(gradient));
  if (!(g > 0.0)) return false;
  const OrcaVec2 n = gradient * (1.0 / g);
  const double distance = value / g;  // first-order distance to the boundary (m)
  line.normal = n;
  line.point = n * (-(distance - radius_m) / obstacle_time_horizon_s);
  return true;
}

std::size_t solve_velocity_lp_prefix(std::span<const OrcaLine> lines, double v_max_mps, OrcaVec2 preferred_mps,
                                     OrcaVec2& out) {
  return solve_2d(lines, v_max_mps, preferred_mps, Objective::Closest, out);
}

bool solve_velocity_lp(std::span<const OrcaLine> lines, double v_max_mps, OrcaVec2 preferred_mps, OrcaVec2& out) {
  return solve_velocity_lp_prefix(lines, v_max_mps, preferred_mps, out) == lines.size();
}

double max_penetration(std::span<const OrcaLine> lines, OrcaVec2 velocity_mps) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const OrcaLine& line : lines) worst = std::max(worst, -margin(line, velocity_mps));
  return worst;
}

double minimize_max_penetration(std::span<const OrcaLine> lines, std::size_t hard_lines, std::size_t begin,
                                double v_max_mps, OrcaVec2& velocity_mps, std::span<OrcaLine> scratch) {
  if (hard_lines > lines.size() || begin < hard_lines || scratch.size() < lines.size()) {
    throw std::invalid_argument("minimize_max_penetration: need hard_lines <= begin and scratch >= lines");
  }
  // The 3-D LP: minimize delta over (v, delta) with |v| <= v_max, the hard lines, and
  // penetration_j(v) <= delta for the soft lines. Incremental: velocity is optimal for the lines
  // before i with delta (the lines before begin are satisfied: delta = 0). If line i penetrates
  // more than delta, some new optimum has penetration_i = delta: on that plane, minimize
  // penetration_i (maximize n_i . v) subject to the hard lines and penetration_j <= penetration_i
  // for the soft j < i, i.e. (n_j - n_i) . v >= n_j . p_j - n_i . p_i, a 2-D LP.
  double delta = 0.0;
  for (std::size_t i = begin; i < lines.size(); ++i) {
    const OrcaLine& li = lines[i];
    if (-margin(li, velocity_mps) <= delta + kLpEpsilon) continue;
    std::size_t m = 0;
    for (std::size_t h = 0; h < hard_lines; ++h) scratch[m++] = lines[h];
    for (std::size_t j = hard_lines; j < i; ++j) {
      const OrcaVec2 a = lines[j].normal - li.normal;
      const double la = std::sqrt(norm_sq(a));
      // Same direction: the two penetrations differ by a constant, and line j cannot penetrate
      // more than line i here (it does not at the current velocity, whose penetration_i > delta).
      if (la <= kLpEpsilon) continue;
      const double rhs = dot(lines[j].normal, lines[j].point) - dot(li.normal, li.point);
      const OrcaVec2 n = a * (1.0 / la);
      scratch[m++] = OrcaLine{n * (rhs / la), n};
    }
    OrcaVec2 candidate = velocity_mps;
    // Infeasible only through round-off (the 3-D problem is feasible): keep the current velocity.
    if (solve_2d(scratch.first(m), v_max_mps, li.normal, Objective::Direction, candidate) == m) {
      velocity_mps = candidate;
    }
    delta = std::max(delta, -margin(li, velocity_mps));
  }
  return std::max(0.0, max_penetration(lines.subspan(hard_lines), velocity_mps));
}

OrcaSolveReport solve_orca_lp(std::span<const OrcaLine> lines, std::size_t hard_lines, double v_max_mps,
                              OrcaVec2 preferred_mps, std::span<OrcaLine> scratch, OrcaVec2& out) {
  OrcaSolveReport report;
  const std::size_t k = solve_velocity_lp_prefix(lines, v_max_mps, preferred_mps, out);
  if (k == lines.size()) return report;
  report.feasible = false;
  if (k >= hard_lines) {
    report.max_penetration = minimize_max_penetration(lines, hard_lines, k, v_max_mps, out, scratch);
  } else {
    // The hard lines alone are infeasible: every line is soft (out is optimal for lines[0..k)).
    report.hard_relaxed = true;
    report.max_penetration = minimize_max_penetration(lines, 0, k, v_max_mps, out, scratch);
  }
  return report;
}

OrcaResult orca_velocities(const OrcaLpSettings& settings, std::span<const double> positions,
                           std::span<const double> radii_m, std::span<const double> velocities,
                           std::span<const double> preferred, std::span<const double> obstacle_values,
                           std::span<const double> obstacle_gradients, double period_s, OrcaWorkspace& workspace,
                           std::span<double> out) {
  const std::size_t n = radii_m.size();
  if (positions.size() != 2 * n || velocities.size() != 2 * n || preferred.size() != 2 * n || out.size() != 2 * n) {
    throw std::invalid_argument("orca_velocities: positions, velocities, preferred and out need 2 N entries for " +
                                std::to_string(n) + " radii");
  }
  OrcaResult result;
  if (n == 0) return result;
  const std::size_t w_count = obstacle_values.size() / n;
  if (obstacle_values.size() != n * w_count || obstacle_gradients.size() != 2 * n * w_count) {
    throw std::invalid_argument("orca_velocities: obstacle values need N W entries and gradients 2 N W");
  }
  if (n > workspace.robots() || w_count > workspace.obstacles()) {
    throw std::invalid_argument("orca_velocities: the workspace was sized for fewer robots or obstacles");
  }
  if (!(settings.time_horizon_s > 0.0) || !(settings.obstacle_time_horizon_s > 0.0) || !(period_s > 0.0) ||
      !(settings.max_speed_mps >= 0.0)) {
    throw std::invalid_argument("orca_velocities: the horizons and the period must be positive, v_max >= 0");
  }
  const double v_max = settings.max_speed_mps;
  const double reach = settings.neighbor_distance_m;
  auto pos = [&](std::size_t i) { return OrcaVec2{positions[2 * i], positions[2 * i + 1]}; };
  auto vel = [&](std::size_t i) { return OrcaVec2{velocities[2 * i], velocities[2 * i + 1]}; };
  auto cuts_disc = [&](const OrcaLine& line) { return dot(line.normal, line.point) > -v_max; };

  // Sort-and-sweep along x (ties by index: deterministic).
  std::span<std::size_t> order(workspace.order_.data(), n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return positions[2 * a] < positions[2 * b] || (positions[2 * a] == positions[2 * b] && a < b);
  });
  for (std::size_t k = 0; k < n; ++k) workspace.rank_[order[k]] = k;

  std::span<OrcaLine> lines(workspace.lines_.data(), w_count + n);
  std::span<OrcaLine> scratch(workspace.scratch_.data(), w_count + n);
  for (std::size_t i = 0; i < n; ++i) {
    const OrcaVec2 xi = pos(i);
    const OrcaVec2 vi = vel(i);
    std::size_t m = 0;
    for (std::size_t w = 0; w < w_count; ++w) {
      const std::size_t idx = i * w_count + w;
      OrcaLine line;
      if (orca_obstacle_line(obstacle_values[idx], {obstacle_gradients[2 * idx], obstacle_gradients[2 * idx + 1]},
                             settings.obstacle_margin_m < 0.0 ? radii_m[i] : settings.obstacle_margin_m,
                             settings.obstacle_time_horizon_s, line) &&
          cuts_disc(line)) {
        lines[m++] = line;
      }
    }
    const std::size_t hard = m;

    std::size_t count = 0;
    const std::size_t k = workspace.rank_[i];
    auto consider = [&](std::size_t j) {
      if (norm_sq(pos(j) - xi) < reach * reach) workspace.neighbors_[count++] = j;
    };
    for (std::size_t kk = k; kk-- > 0;) {
      if (xi.x - positions[2 * order[kk]] >= reach) break;
      consider(order[kk]);
    }
    for (std::size_t kk = k + 1; kk < n; ++kk) {
      if (positions[2 * order[kk]] - xi.x >= reach) break;
      consider(order[kk]);
    }
    std::sort(workspace.neighbors_.begin(), workspace.neighbors_.begin() + static_cast<std::ptrdiff_t>(count));
    for (std::size_t c = 0; c < count; ++c) {
      const std::size_t j = workspace.neighbors_[c];
      bool colliding = false;
      const OrcaLine line = orca_pair_line(pos(j) - xi, radii_m[i] + radii_m[j], vi, vel(j), settings.time_horizon_s,
                                           period_s, colliding);
      if (colliding) ++result.colliding_pairs;
      if (cuts_disc(line)) lines[m++] = line;
    }
    result.lines_total += m;

    OrcaVec2 v;
    const OrcaSolveReport report = solve_orca_lp(std::span<const OrcaLine>(lines.data(), m), hard, v_max,
                                                 {preferred[2 * i], preferred[2 * i + 1]}, scratch, v);
    if (!report.feasible) ++result.infeasible_robots;
    if (report.hard_relaxed) ++result.obstacle_relaxed_robots;
    out[2 * i] = v.x;
    out[2 * i + 1] = v.y;
  }
  return result;
}

}  // namespace hybridnav::controller
