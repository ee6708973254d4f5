// ORCA: the VO half-plane, the 2-D LP and the 3-D fallback against brute force, reciprocity,
// an 8-robot antipodal swap, a disc obstacle, and no heap allocations per call.

#include "controller/orca.hpp"

#include <catch2/catch.hpp>

#include "allocation_counter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

using namespace hybridnav;
using namespace hybridnav::controller;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTick = 0.033;  // s

double dot(OrcaVec2 a, OrcaVec2 b) { return a.x * b.x + a.y * b.y; }
OrcaVec2 sub(OrcaVec2 a, OrcaVec2 b) { return {a.x - b.x, a.y - b.y}; }
OrcaVec2 add(OrcaVec2 a, OrcaVec2 b) { return {a.x + b.x, a.y + b.y}; }
OrcaVec2 scale(OrcaVec2 a, double s) { return {a.x * s, a.y * s}; }
double norm(OrcaVec2 a) { return std::sqrt(dot(a, a)); }

// ---- brute force for the 2-D LP -------------------------------------------------------------

bool feasible(const std::vector<OrcaLine>& lines, double v_max, OrcaVec2 v, double tol = 1e-10) {
  if (norm(v) > v_max + tol) return false;
  for (const OrcaLine& l : lines) {
    if (dot(l.normal, sub(v, l.point)) < -tol) return false;
  }
  return true;
}

// Intersections of the line {v : n . v = c} with the circle |v| = R.
void line_circle(OrcaVec2 n, double c, double radius, std::vector<OrcaVec2>& out) {
  const double nn = norm(n);
  if (nn < 1e-15) return;
  const OrcaVec2 u = scale(n, 1.0 / nn);
  const double d = c / nn;  // signed distance of the line from the origin
  const double h2 = radius * radius - d * d;
  if (h2 < 0.0) return;
  const double h = std::sqrt(h2);
  const OrcaVec2 foot = scale(u, d);
  const OrcaVec2 t{-u.y, u.x};
  out.push_back(add(foot, scale(t, h)));
  out.push_back(sub(foot, scale(t, h)));
}

// Intersection of n1 . v = c1 and n2 . v = c2.
bool line_line(OrcaVec2 n1, double c1, OrcaVec2 n2, double c2, OrcaVec2& v) {
  const double det = n1.x * n2.y - n1.y * n2.x;
  if (std::abs(det) < 1e-14) return false;
  v = {(c1 * n2.y - c2 * n1.y) / det, (n1.x * c2 - n2.x * c1) / det};
  return true;
}

// The optimum by enumeration: every point where the optimum can sit, keep the feasible one
// closest to preferred. False when none is feasible.
bool brute_force_lp(const std::vector<OrcaLine>& lines, double v_max, OrcaVec2 pref, OrcaVec2& best) {
  std::vector<OrcaVec2> cands;
  cands.push_back(pref);
  const double np = norm(pref);
  if (np > 0.0) cands.push_back(scale(pref, v_max / np));  // closest circle point
  for (std::size_t a = 0; a < lines.size(); ++a) {
    const OrcaLine& la = lines[a];
    const double ca = dot(la.normal, la.point);
    cands.push_back(sub(pref, scale(la.normal, dot(la.normal, pref) - ca)));  // projection
    line_circle(la.normal, ca, v_max, cands);
    for (std::size_t b = a + 1; b < lines.size(); ++b) {
      OrcaVec2 v;
      if (line_line(la.normal, ca, lines[b].normal, dot(lines[b].normal, lines[b].point), v)) cands.push_back(v);
    }
  }
  double best_d = std::numeric_limits<double>::infinity();
  for (const OrcaVec2& c : cands) {
    if (!feasible(lines, v_max, c)) continue;
    const double d = norm(sub(c, pref));
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best_d < std::numeric_limits<double>::infinity();
}

// The smallest largest penetration into lines[hard..] over the disc and lines[0..hard), by
// enumerating the vertices of the 3-D problem (v, delta).
double brute_force_minimax(const std::vector<OrcaLine>& lines, std::size_t hard, double v_max) {
  const std::vector<OrcaLine> hard_lines(lines.begin(), lines.begin() + static_cast<std::ptrdiff_t>(hard));
  struct Plane {
    OrcaVec2 n;
    double c;
  };  // n . v = c
  std::vector<Plane> bisectors, hard_planes;
  for (std::size_t h = 0; h < hard; ++h) hard_planes.push_back({lines[h].normal, dot(lines[h].normal, lines[h].point)});
  std::vector<OrcaVec2> cands;
  for (std::size_t a = hard; a < lines.size(); ++a) {
    cands.push_back(scale(lines[a].normal, v_max));  // the soft plane tangent to the cylinder
    for (std::size_t b = a + 1; b < lines.size(); ++b) {
      // penetration_a = penetration_b: (n_b - n_a) . v = n_b . p_b - n_a . p_a.
      bisectors.push_back({sub(lines[b].normal, lines[a].normal),
                           dot(lines[b].normal, lines[b].point) - dot(lines[a].normal, lines[a].point)});
    }
  }
  std::vector<Plane> all = bisectors;
  all.insert(all.end(), hard_planes.begin(), hard_planes.end());
  for (const Plane& p : all) line_circle(p.n, p.c, v_max, cands);
  for (std::size_t a = 0; a < all.size(); ++a) {
    for (std::size_t b = a + 1; b < all.size(); ++b) {
      OrcaVec2 v;
      if (line_line(all[a].n, all[a].c, all[b].n, all[b].c, v)) cands.push_back(v);
    }
  }
  const std::vector<OrcaLine> soft(lines.begin() + static_cast<std::ptrdiff_t>(hard), lines.end());
  double best = std::numeric_limits<double>::infinity();
  for (const OrcaVec2& c : cands) {
    if (!feasible(hard_lines, v_max, c)) continue;
    best = std::min(best, max_penetration(soft, c));
  }
  return best;
}

OrcaLine random_line(std::mt19937_64& rng, double spread) {
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> coord(-spread, spread);
  const double a = angle(rng);
  return OrcaLine{{coord(rng), coord(rng)}, {std::cos(a), std::sin(a)}};
}

// ---- pure-math simulation -------------------------------------------------------------------

struct Sim {
  std::vector<double> x, v, goals, radii, pref, out;
  std::vector<double> obstacle_values, obstacle_gradients;
};

// pref_i = clamp to v_max of gain (goal_i - x_i), turned clockwise by keep_right_rad.
void preferred_towards_goals(Sim& s, double gain, double v_max, double keep_right_rad = 0.0) {
  const double c = std::cos(keep_right_rad), sn = std::sin(keep_right_rad);
  for (std::size_t i = 0; i < s.radii.size(); ++i) {
    double px = gain * (s.goals[2 * i] - s.x[2 * i]);
    double py = gain * (s.goals[2 * i + 1] - s.x[2 * i + 1]);
    const double n = std::hypot(px, py);
    if (n > v_max) {
      px *= v_max / n;
      py *= v_max / n;
    }
    s.pref[2 * i] = c * px + sn * py;
    s.pref[2 * i + 1] = -sn * px + c * py;
  }
}

double min_pair_gap(const Sim& s) {  // min over pairs of |x_i - x_j| - (r_i + r_j)
  double gap = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.radii.size(); ++i) {
    for (std::size_t j = i + 1; j < s.radii.size(); ++j) {
      gap =
          std::min(gap, std::hypot(s.x[2 * i] - s.x[2 * j], s.x[2 * i + 1] - s.x[2 * j + 1]) - s.radii[i] - s.radii[j]);
    }
  }
  return gap;
}

// Is relative velocity v in VO^tau for relative position p, combined radius r?
bool in_vo(OrcaVec2 p, double r, OrcaVec2 v, double tau, double tol = 0.0) {
  const double vv = dot(v, v);
  const double t = vv > 0.0 ? std::clamp(dot(p, v) / vv, 0.0, tau) : 0.0;
  return norm(sub(scale(v, t), p)) < r - tol;
}

}  // namespace

TEST_CASE("orca: the pair half-plane on analytic cases", "[orca]") {
  // p = (1, 0), r = 0.5, tau = 1: legs at +-30 degrees, cut-off disc D((1, 0), 0.5).
  bool colliding = true;
  // Relative velocity at the cut-off centre: equidistant (0.5) from both legs and the arc; the
  // left leg's tangent point wins.
  OrcaLine l = orca_pair_line({1.0, 0.0}, 0.5, {0.5, 0.0}, {-0.5, 0.0}, 1.0, 0.033, colliding);
  CHECK_FALSE(colliding);
  const double s3 = std::sqrt(3.0);
  CHECK(l.normal.x == Approx(-0.5).margin(1e-12));
  CHECK(l.normal.y == Approx(s3 / 2).margin(1e-12));
  // u = T_L - v = (0.75, s3/4) - (1, 0); point = v_i + u / 2.
  CHECK(l.point.x == Approx(0.5 - 0.125).margin(1e-12));
  CHECK(l.point.y == Approx(s3 / 8).margin(1e-12));
  // Moving sideways, v = (0, 1): outside VO, nearest the arc at e = (-1, 1)/sqrt 2.
  l = orca_pair_line({1.0, 0.0}, 0.5, {0.0, 1.0}, {0.0, 0.0}, 1.0, 0.033, colliding);
  const double h = 1.0 / std::sqrt(2.0);
  CHECK(l.normal.x == Approx(-h).margin(1e-12));
  CHECK(l.normal.y == Approx(h).margin(1e-12));
  const OrcaVec2 closest{1.0 - 0.5 * h, 0.5 * h};
  CHECK(l.point.x == Approx(0.5 * closest.x).margin(1e-12));
  CHECK(l.point.y == Approx(1.0 + 0.5 * (closest.y - 1.0)).margin(1e-12));
  // Overlapping (|p| = 0.4 < r = 0.5), at rest: leave D(p / T, r / T) moving apart.
  l = orca_pair_line({0.4, 0.0}, 0.5, {0.0, 0.0}, {0.0, 0.0}, 1.0, 0.1, colliding);
  CHECK(colliding);
  CHECK(l.normal.x == Approx(-1.0));
  CHECK(l.normal.y == Approx(0.0).margin(1e-15));
  // The boundary point of D((4, 0), 5) nearest v = 0 is (-1, 0): u = (-1, 0), point = u / 2.
  CHECK(l.point.x == Approx(-0.5));
}

TEST_CASE("orca: u reaches the nearest point of the VO boundary (random cases, dense sampling)", "[orca]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const double tau = 0.5 + 2.0 * u01(rng);
    const double r = 0.1 + 0.3 * u01(rng);
    const double dist = r * (1.05 + 3.0 * u01(rng));
    const double a = 2 * kPi * u01(rng);
    const OrcaVec2 p{dist * std::cos(a), dist * std::sin(a)};
    const OrcaVec2 vi{u01(rng) - 0.5, u01(rng) - 0.5};
    const OrcaVec2 vj{u01(rng) - 0.5, u01(rng) - 0.5};
    bool colliding = true;
    const OrcaLine l = orca_pair_line(p, r, vi, vj, tau, 0.033, colliding);
    REQUIRE_FALSE(colliding);
    CHECK(norm(l.normal) == Approx(1.0));
    const OrcaVec2 v = sub(vi, vj);
    const OrcaVec2 u = scale(sub(l.point, vi), 2.0);
    const OrcaVec2 q = add(v, u);  // claimed nearest boundary point
    // On the boundary, with n pointing out of VO.
    CHECK(in_vo(p, r, sub(q, scale(l.normal, 1e-6)), tau));
    CHECK_FALSE(in_vo(p, r, add(q, scale(l.normal, 1e-6)), tau));
    // |u| is the distance to the boundary: sample the boundary densely (arc and legs).
    double best = std::numeric_limits<double>::infinity();
    const OrcaVec2 c = scale(p, 1.0 / tau);
    for (int k = 0; k < 20000; ++k) {
      const double th = 2 * kPi * k / 20000.0;
      const OrcaVec2 b = add(c, {r / tau * std::cos(th), r / tau * std::sin(th)});
      // keep only boundary points of VO: on the circle and not strictly inside the cone beyond it
      if (in_vo(p, r, add(b, scale(sub(b, c), 1e-9)), tau) || !in_vo(p, r, sub(b, scale(sub(b, c), 1e-9)), tau))
        continue;
      best = std::min(best, norm(sub(b, v)));
    }
    const double half = std::asin(r / dist);
    for (int side = -1; side <= 1; side += 2) {
      const double la = a + side * half;
      const OrcaVec2 d{std::cos(la), std::sin(la)};
      const double t0 = dot(c, d);
      const double t = std::max(t0, dot(v, d));  // the ray's nearest point, exactly
      best = std::min(best, norm(sub(scale(d, t), v)));
    }
    CHECK(norm(u) == Approx(best).margin(2e-4 * (r / tau)));
    CHECK(norm(u) <= best + 1e-12);
  }
}

TEST_CASE("orca: the 2-D LP matches brute force on random half-plane sets", "[orca][lp]") {
  std::mt19937_64 rng(2011);
  std::uniform_int_distribution<int> count(0, 9);
  std::uniform_real_distribution<double> coord(-0.3, 0.3);
  const double v_max = 0.2;
  int n_feasible = 0, n_infeasible = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    std::vector<OrcaLine> lines(static_cast<std::size_t>(count(rng)));
    for (OrcaLine& l : lines) l = random_line(rng, 0.25);
    const OrcaVec2 pref{coord(rng), coord(rng)};
    OrcaVec2 lp{}, bf{};
    const bool lp_ok = solve_velocity_lp(lines, v_max, pref, lp);
    const bool bf_ok = brute_force_lp(lines, v_max, pref, bf);
    REQUIRE(lp_ok == bf_ok);
    if (lp_ok) {
      ++n_feasible;
      CHECK(feasible(lines, v_max, lp, 1e-12));
      CHECK(lp.x == Approx(bf.x).margin(1e-9));
      CHECK(lp.y == Approx(bf.y).margin(1e-9));
    } else {
      ++n_infeasible;
    }
  }
  // Both regimes are exercised.
  CHECK(n_feasible > 1500);
  CHECK(n_infeasible > 1500);
}

TEST_CASE("orca: the 3-D fallback minimizes the largest penetration", "[orca][lp]") {
  const double v_max = 0.2;
  std::vector<OrcaLine> scratch(32);
  SECTION("analytic: two opposite lines 0.2 m/s apart and a third slack one") {
    // v.x >= 0.1 and v.x <= -0.1: the best is v.x = 0, penetration 0.1 into both.
    const std::vector<OrcaLine> lines{{{0.1, 0.0}, {1.0, 0.0}}, {{-0.1, 0.0}, {-1.0, 0.0}}, {{0.0, -0.5}, {0.0, 1.0}}};
    OrcaVec2 v;
    const OrcaSolveReport r = solve_orca_lp(lines, 0, v_max, {0.15, 0.05}, scratch, v);
    CHECK_FALSE(r.feasible);
    CHECK(r.max_penetration == Approx(0.1).margin(1e-12));
    CHECK(v.x == Approx(0.0).margin(1e-12));
    CHECK(std::hypot(v.x, v.y) <= v_max + 1e-12);
  }
  SECTION("analytic: a hard line is kept") {
    // Hard: v.y >= 0.15. Soft: v.y <= 0 and v.x >= 0.19 (outside the disc where v.y >= 0.15).
    const std::vector<OrcaLine> lines{{{0.0, 0.15}, {0.0, 1.0}}, {{0.0, 0.0}, {0.0, -1.0}}, {{0.19, 0.0}, {1.0, 0.0}}};
    OrcaVec2 v;
    const OrcaSolveReport r = solve_orca_lp(lines, 1, v_max, {0.0, 0.0}, scratch, v);
    CHECK_FALSE(r.feasible);
    CHECK_FALSE(r.hard_relaxed);
    CHECK(v.y >= 0.15 - 1e-12);
    CHECK(r.max_penetration == Approx(brute_force_minimax(lines, 1, v_max)).margin(1e-9));
    CHECK(r.max_penetration == Approx(max_penetration(std::span(lines).subspan(1), v)).margin(1e-15));
  }
  SECTION("random infeasible sets, with 0 to 2 hard lines, against vertex enumeration") {
    std::mt19937_64 rng(2009);
    std::uniform_int_distribution<int> count(2, 9);
    std::uniform_int_distribution<int> hard_count(0, 2);
    std::uniform_real_distribution<double> coord(-0.3, 0.3);
    int checked = 0, with_hard = 0;
    for (int trial = 0; checked < 1500 && trial < 100000; ++trial) {
      std::vector<OrcaLine> lines(static_cast<std::size_t>(count(rng)));
      for (OrcaLine& l : lines) l = random_line(rng, 0.3);
      const std::size_t hard = std::min<std::size_t>(static_cast<std::size_t>(hard_count(rng)), lines.size() - 1);
      const OrcaVec2 pref{coord(rng), coord(rng)};
      OrcaVec2 v;
      // Hard lines that are feasible together, and a full set that is not.
      if (!solve_velocity_lp(std::span(lines).first(hard), v_max, pref, v)) continue;
      if (solve_velocity_lp(lines, v_max, pref, v)) continue;
      const OrcaSolveReport r = solve_orca_lp(lines, hard, v_max, pref, scratch, v);
      REQUIRE_FALSE(r.feasible);
      REQUIRE_FALSE(r.hard_relaxed);
      ++checked;
      if (hard > 0) ++with_hard;
      const double best = brute_force_minimax(lines, hard, v_max);
      CHECK(r.max_penetration == Approx(best).margin(1e-9));
      CHECK(feasible(std::vector<OrcaLine>(lines.begin(), lines.begin() + static_cast<std::ptrdiff_t>(hard)), v_max, v,
                     1e-12));
    }
    CHECK(checked == 1500);
    CHECK(with_hard > 500);
  }
  SECTION("hard lines that are infeasible alone: all lines become soft") {
    const std::vector<OrcaLine> lines{{{0.1, 0.0}, {1.0, 0.0}}, {{-0.1, 0.0}, {-1.0, 0.0}}, {{0.0, 0.05}, {0.0, 1.0}}};
    OrcaVec2 v;
    const OrcaSolveReport r = solve_orca_lp(lines, 2, v_max, {0.0, 0.0}, scratch, v);
    CHECK(r.hard_relaxed);
    CHECK(r.max_penetration == Approx(brute_force_minimax(lines, 0, v_max)).margin(1e-9));
    CHECK(r.max_penetration == Approx(0.1).margin(1e-12));
    CHECK(v.y >= 0.05 - 0.1 - 1e-12);
  }
}

TEST_CASE("orca: reciprocity, two robots head-on with a tiny lateral offset", "[orca][sim]") {
  const OrcaLpSettings settings;  // tau 2 s, v_max 0.2 m/s, neighbours within 1 m
  Sim s;
  // Point-symmetric about the origin: robot 1 is robot 0 turned by 180 degrees.
  s.x = {-0.8, -0.002, 0.8, 0.002};
  s.goals = {0.8, -0.002, -0.8, 0.002};
  s.radii = {0.08, 0.08};
  s.v.assign(4, 0.0);
  s.pref.assign(4, 0.0);
  s.out.assign(4, 0.0);
  OrcaWorkspace ws(2, 0);
  double min_gap = std::numeric_limits<double>::infinity();
  double max_lateral = 0.0;
  bool avoided = false;
  for (int tick = 0; tick < static_cast<int>(30.0 / kTick); ++tick) {
    preferred_towards_goals(s, 1.0, settings.max_speed_mps);
    const OrcaResult r = orca_velocities(settings, s.x, s.radii, s.v, s.pref, {}, {}, kTick, ws, s.out);
    REQUIRE(r.infeasible_robots == 0);
    // Symmetric velocities: the same avoidance effort, on opposite sides.
    REQUIRE(s.out[0] == Approx(-s.out[2]).margin(1e-12));
    REQUIRE(s.out[1] == Approx(-s.out[3]).margin(1e-12));
    const double effort0 = std::hypot(s.out[0] - s.pref[0], s.out[1] - s.pref[1]);
    const double effort1 = std::hypot(s.out[2] - s.pref[2], s.out[3] - s.pref[3]);
    REQUIRE(effort0 == Approx(effort1).margin(1e-12));
    if (effort0 > 1e-6) {
      avoided = true;
      // Each took half: together the relative velocity leaves VO^tau (no contact within tau).
      const OrcaVec2 p{s.x[2] - s.x[0], s.x[3] - s.x[1]};
      const OrcaVec2 vrel{s.out[0] - s.out[2], s.out[1] - s.out[3]};
      CHECK_FALSE(in_vo(p, 0.16, vrel, settings.time_horizon_s, 1e-9));
    }
    for (std::size_t k = 0; k < 4; ++k) {
      s.x[k] += s.out[k] * kTick;
      s.v[k] = s.out[k];
    }
    min_gap = std::min(min_gap, min_pair_gap(s));
    max_lateral = std::max(max_lateral, std::abs(s.x[1] + 0.002));
  }
  CHECK(avoided);
  CHECK(min_gap >= 0.0);      // never closer than r_i + r_j
  CHECK(max_lateral > 0.05);  // they really went around each other (sideways by > 5 cm each)
  CHECK(std::hypot(s.x[0] - 0.8, s.x[1] + 0.002) < 0.01);
  CHECK(std::hypot(s.x[2] + 0.8, s.x[3] - 0.002) < 0.01);
}

namespace {

// The swap with preferred velocities pointing straight at the goals is perfectly symmetric: ORCA
// then slows every robot radially into a ring of touching robots around the centre, where each
// one's two neighbours leave it only outward velocities, and nobody moves again (a jam, safe but
// stuck; the same happens with RVO2's own circle parameters at N = 8 or 20). A "keep right"
// convention, the preferred velocity turned clockwise by 0.05 rad (3 degrees), breaks the
// symmetry: the robots go round the centre like a roundabout. The proportional law turned by less
// than 90 degrees still converges to the goal.
Sim antipodal_circle(std::size_t n, double circle_m, double radius_m) {
  Sim s;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2 * kPi * static_cast<double>(i) / static_cast<double>(n);
    s.x.push_back(circle_m * std::cos(a));
    s.x.push_back(circle_m * std::sin(a));
    s.goals.push_back(-circle_m * std::cos(a));
    s.goals.push_back(-circle_m * std::sin(a));
    s.radii.push_back(radius_m);
  }
  s.v.assign(2 * n, 0.0);
  s.pref.assign(2 * n, 0.0);
  s.out.assign(2 * n, 0.0);
  return s;
}

struct SwapOutcome {
  double min_gap_m{std::numeric_limits<double>::infinity()};
  double arrived_s{-1.0};  // first time all robots are within 5 cm of their goals
  std::size_t fallback_ticks{0};
};

SwapOutcome run_swap(Sim& s, const OrcaLpSettings& settings, double keep_right_rad, double duration_s) {
  const std::size_t n = s.radii.size();
  OrcaWorkspace ws(n, 0);
  SwapOutcome o;
  for (int tick = 0; tick * kTick < duration_s; ++tick) {
    preferred_towards_goals(s, 1.0, settings.max_speed_mps, keep_right_rad);
    const OrcaResult r = orca_velocities(settings, s.x, s.radii, s.v, s.pref, {}, {}, kTick, ws, s.out);
    o.fallback_ticks += r.infeasible_robots > 0;
    for (std::size_t k = 0; k < 2 * n; ++k) {
      s.x[k] += s.out[k] * kTick;  // current velocity = last output
      s.v[k] = s.out[k];
    }
    o.min_gap_m = std::min(o.min_gap_m, min_pair_gap(s));
    double worst = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      worst = std::max(worst, std::hypot(s.x[2 * i] - s.goals[2 * i], s.x[2 * i + 1] - s.goals[2 * i + 1]));
    }
    if (worst < 0.05 && o.arrived_s < 0.0) o.arrived_s = tick * kTick;
  }
  return o;
}

}  // namespace

TEST_CASE("orca: 8 robots swap antipodal positions on a 0.8 m circle", "[orca][sim]") {
  const OrcaLpSettings settings;  // tau 2 s, v_max 0.2 m/s, neighbours within 1 m
  Sim s = antipodal_circle(8, 0.8, 0.08);
  const SwapOutcome o = run_swap(s, settings, 0.05, 60.0);
  INFO("min gap " << o.min_gap_m << " m, fallback ticks " << o.fallback_ticks << ", all within 5 cm at " << o.arrived_s
                  << " s");
  // Tolerance: 1 mm below r_i + r_j (a velocity held for T = 33 ms; the measured gap stays >= 0).
  CHECK(o.min_gap_m > -1e-3);
  CHECK(o.arrived_s > 0.0);
  CHECK(o.arrived_s < 60.0);
}

TEST_CASE("orca: the exactly symmetric swap is safe (it jams, see above)", "[orca][sim]") {
  const OrcaLpSettings settings;
  Sim s = antipodal_circle(8, 0.8, 0.08);
  const SwapOutcome o = run_swap(s, settings, 0.0, 30.0);
  INFO("min gap " << o.min_gap_m << " m, arrived " << o.arrived_s << " s");
  CHECK(o.min_gap_m > -1e-3);
}

TEST_CASE("orca: a robot driving at a disc obstacle stays outside", "[orca][sim]") {
  const double big_r = 0.3;  // s(x, y) = x^2 + y^2 - R^2, free where s > 0
  const OrcaLpSettings settings;
  for (const double offset : {0.0, 0.03}) {
    Sim s;
    s.x = {-1.0, offset};
    s.goals = {1.0, offset};
    s.radii = {0.08};
    s.v.assign(2, 0.0);
    s.pref.assign(2, 0.0);
    s.out.assign(2, 0.0);
    s.obstacle_values.assign(1, 0.0);
    s.obstacle_gradients.assign(2, 0.0);
    OrcaWorkspace ws(1, 1);
    double min_clearance = std::numeric_limits<double>::infinity();
    for (int tick = 0; tick * kTick < 40.0; ++tick) {
      preferred_towards_goals(s, 1.0, settings.max_speed_mps);
      s.obstacle_values[0] = s.x[0] * s.x[0] + s.x[1] * s.x[1] - big_r * big_r;
      s.obstacle_gradients[0] = 2 * s.x[0];
      s.obstacle_gradients[1] = 2 * s.x[1];
      const OrcaResult r = orca_velocities(settings, s.x, s.radii, s.v, s.pref, s.obstacle_values, s.obstacle_gradients,
                                           kTick, ws, s.out);
      REQUIRE(r.infeasible_robots == 0);
      s.x[0] += s.out[0] * kTick;
      s.x[1] += s.out[1] * kTick;
      s.v = s.out;
      min_clearance = std::min(min_clearance, std::hypot(s.x[0], s.x[1]) - big_r - s.radii[0]);
    }
    INFO("offset " << offset << ": min clearance " << min_clearance << " m, end x " << s.x[0]);
    CHECK(min_clearance >= 0.0);
    if (offset == 0.0) {
      CHECK(s.x[0] < -big_r);  // head-on: stops in front of the obstacle
    } else {
      CHECK(std::hypot(s.x[0] - 1.0, s.x[1] - offset) < 0.05);  // slides around it to the goal
    }
  }
}

TEST_CASE("orca: no heap allocations per call, fallback included", "[orca][alloc]") {
  if (!test::allocation_counting_available()) {
    WARN("allocation counting is not available in sanitizer builds");
    return;
  }
  // 12 robots crowded into 0.5 m with velocities aimed at the centre: fallbacks happen.
  const std::size_t n = 12, w = 1;
  Sim s;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2 * kPi * static_cast<double>(i) / static_cast<double>(n);
    s.x.push_back(0.25 * std::cos(a));
    s.x.push_back(0.25 * std::sin(a));
    s.v.push_back(-0.2 * std::cos(a));
    s.v.push_back(-0.2 * std::sin(a));
    s.goals.push_back(-s.x[2 * i]);
    s.goals.push_back(-s.x[2 * i + 1]);
    s.radii.push_back(0.07);
    // A half-plane obstacle y > -0.4: s = y + 0.4, gradient (0, 1).
    s.obstacle_values.push_back(s.x[2 * i + 1] + 0.4);
    s.obstacle_gradients.push_back(0.0);
    s.obstacle_gradients.push_back(1.0);
  }
  s.pref.assign(2 * n, 0.0);
  s.out.assign(2 * n, 0.0);
  preferred_towards_goals(s, 1.0, 0.2);
  OrcaWorkspace ws(n, w);
  const OrcaLpSettings settings;
  std::size_t fallbacks = 0, lines = 0;
  test::AllocationCounter counter;
  for (int tick = 0; tick < 100; ++tick) {
    const OrcaResult r =
        orca_velocities(settings, s.x, s.radii, s.v, s.pref, s.obstacle_values, s.obstacle_gradients, kTick, ws, s.out);
    fallbacks += r.infeasible_robots;
    lines += r.lines_total;
    s.x[0] += 1e-4;
  }
  CHECK(counter.count() == 0);
  CHECK(fallbacks > 0);
  CHECK(lines > 100 * n);
  std::vector<double> probe(10);  // the counter itself works
  CHECK(counter.count() == 1);
}
