#pragma once
// ORCA, optimal reciprocal collision avoidance (van den Berg, Guy, Lin, Manocha, "Reciprocal
// n-body collision avoidance", ISRR 2009 / Springer 2011), as pure math on the holonomic
// velocity of each robot's controlled point P (m/s, world frame).
//
// Per robot i and tick:
// - Neighbours: every robot j with |x_j - x_i| < neighbor_distance_m (sort-and-sweep along x
//   on a preallocated index array, then the neighbours in increasing index j).
// - One ORCA half-plane per neighbour. With p = x_j - x_i, r = r_i + r_j and the current
//   relative velocity v = v_i - v_j, VO = { v : |t v - p| < r for some t in [0, tau] } (a cone
//   truncated by the disc D(p / tau, r / tau)); u = (closest point of the boundary of VO to v) - v
//   and n is VO's outward normal there; ORCA_i = { v' : (v' - (v_i + u / 2)) . n >= 0 }. When
//   the pair already overlaps (|p| <= r) the horizon is the control period: u takes v to the
//   boundary of the disc D(p / T, r / T), so that the overlap is resolved within one period.
// - One line per obstacle w (the obstacle's value s = s_w(x_i) > 0 in free space and its
//   gradient g, already oriented, are inputs): the boundary is linearized at x_i, n = g / |g|,
//   d = s / |g| (a first-order distance estimate) and the line is n . v >= -(d - r_i) / tau_obst.
//   Obstacle lines are hard constraints (the obstacle does not share the effort) and come first.
//   A line with a zero gradient is omitted.
// - A line whose half-plane contains the whole speed disc (normal . point <= -v_max, e.g. a far
//   obstacle with (d - r_i) / tau_obst >= v_max) is omitted: it changes neither LP's optimum.
// - The 2-D LP: the velocity closest to the preferred one in { |v| <= v_max } and all lines,
//   solved incrementally in the lines' order (a violated line gives a 1-D problem on it; no
//   randomization: deterministic, and exact for this strictly convex objective).
// - When that LP is infeasible, the 3-D fallback: over { |v| <= v_max } and the obstacle lines,
//   the velocity that minimizes the largest penetration max_j -(v - point_j) . n_j into the
//   neighbour lines, again incremental in the lines' order. If the obstacle lines alone are
//   infeasible, every line (obstacles included) is treated as soft in that minimization.

#include <cstddef>
#include <span>
#include <vector>

namespace hybridnav::controller {

struct OrcaLpSettings;
struct OrcaResult;
class OrcaWorkspace;

/// A 2-D vector (m or m/s, world frame).
struct OrcaVec2 {
  double x{0.0};
  double y{0.0};
};

/// A half-plane { v : normal . (v - point) >= 0 } in velocity space (m/s); normal is a unit vector.
struct OrcaLine {
  OrcaVec2 point;
  OrcaVec2 normal;
};

/// ORCA's parameters.
struct OrcaLpSettings {
  double time_horizon_s{2.0};           ///< tau for robot pairs (s)
  double obstacle_time_horizon_s{2.0};  ///< tau_obst for the obstacle lines (s)
  /// Robots closer than this are neighbours (m). 1.0 m = 2 v_max tau + 0.2 m: every pair with a
  /// combined radius up to 0.2 m whose VO reaches relative speeds up to 2 v_max at the defaults.
  double neighbor_distance_m{1.0};
  double max_speed_mps{0.2};  ///< v_max: the speed disc of every robot (m/s)
  /// Distance kept from an obstacle's boundary (m). Scenario boundaries are already enlarged by
  /// the robot's size (as in the paper), so the controller passes 0; a negative value means
  /// "each robot's radius" (for boundaries that are the bare obstacle).
  double obstacle_margin_m{-1.0};
};

/// What one call did.
struct OrcaResult {
  std::size_t infeasible_robots{0};        ///< robots where the 3-D fallback ran
  std::size_t obstacle_relaxed_robots{0};  ///< of those, robots whose obstacle lines alone were infeasible
  std::size_t lines_total{0};              ///< half-planes kept (neighbour and obstacle lines), all robots
  std::size_t colliding_pairs{0};          ///< ordered pairs (i, j) already overlapping (|p| <= r_i + r_j)
};

/// Preallocated buffers for orca_velocities: sized for a number of robots and obstacles.
class OrcaWorkspace {
 public:
  /// Buffers for `robots` robots and `obstacles` obstacles per robot.
  OrcaWorkspace(std::size_t robots, std::size_t obstacles);
  std::size_t robots() const { return robots_; }
  std::size_t obstacles() const { return obstacles_; }

 private:
  friend OrcaResult orca_velocities(const OrcaLpSettings&, std::span<const double>, std::span<const double>,
                                    std::span<const double>, std::span<const double>, std::span<const double>,
                                    std::span<const double>, double, OrcaWorkspace&, std::span<double>);
  std::size_t robots_{0};
  std::size_t obstacles_{0};
  std::vector<std::size_t> order_;      ///< robots sorted by x
  std::vector<std::size_t> rank_;       ///< position of each robot in order_
  std::vector<std::size_t> neighbors_;  ///< one robot's neighbours
  std::vector<OrcaLine> lines_;         ///< one robot's lines (obstacles first)
  std::vector<OrcaLine> scratch_;       ///< the 3-D fallback's projected lines
};

/// The ORCA half-plane of robot i against robot j: relative position p = x_j - x_i (m),
/// combined radius r (m), current velocities v_i, v_j (m/s, world frame), horizon tau (s) and
/// control period T (s, the horizon when |p| <= r). Sets colliding when |p| <= r.
OrcaLine orca_pair_line(OrcaVec2 relative_position_m, double combined_radius_m, OrcaVec2 velocity_i_mps,
                        OrcaVec2 velocity_j_mps, double time_horizon_s, double period_s, bool& colliding);

/// The hard line of one obstacle for a robot of radius r (m): value s > 0 in free space, its
/// gradient (oriented, per m), horizon tau_obst (s): n . v >= -(s / |grad s| - r) / tau_obst.
/// Returns false (no line) when the gradient is zero.
bool orca_obstacle_line(double value, OrcaVec2 gradient, double radius_m, double obstacle_time_horizon_s,
                        OrcaLine& line);

/// The 2-D LP: writes the velocity closest to preferred (m/s) with |v| <= v_max that satisfies
/// every line, processing the lines in order. Returns lines.size() when feasible; otherwise the
/// index of the first line that made it infeasible, and out is the optimum for the lines before it.
std::size_t solve_velocity_lp_prefix(std::span<const OrcaLine> lines, double v_max_mps, OrcaVec2 preferred_mps,
                                     OrcaVec2& out);

/// The 2-D LP as a yes/no: true and the optimum in out when feasible (see solve_velocity_lp_prefix).
bool solve_velocity_lp(std::span<const OrcaLine> lines, double v_max_mps, OrcaVec2 preferred_mps, OrcaVec2& out);

/// Largest penetration max_j -(v - point_j) . normal_j over lines (m/s); -infinity for no lines.
double max_penetration(std::span<const OrcaLine> lines, OrcaVec2 velocity_mps);

/// The 3-D fallback: minimizes the largest penetration into lines[hard_lines..] over the disc
/// |v| <= v_max and the hard lines lines[0..hard_lines). velocity (m/s) must on entry satisfy
/// the disc and lines[0..begin) (begin >= hard_lines), e.g. the output of solve_velocity_lp_prefix;
/// it is improved in place, lines processed in order. scratch holds at least lines.size() lines.
/// Returns the largest penetration into the soft lines at the result (m/s, >= 0).
double minimize_max_penetration(std::span<const OrcaLine> lines, std::size_t hard_lines, std::size_t begin,
                                double v_max_mps, OrcaVec2& velocity_mps, std::span<OrcaLine> scratch);

/// How one robot's velocity was found.
struct OrcaSolveReport {
  bool feasible{true};          ///< the 2-D LP was feasible (no fallback)
  bool hard_relaxed{false};     ///< the hard lines alone were infeasible: all lines were soft
  double max_penetration{0.0};  ///< largest penetration into the soft lines (m/s), 0 when feasible
};

/// One robot's full solve: the 2-D LP over all lines, and when infeasible the 3-D fallback with
/// lines[0..hard_lines) hard (all soft if those alone are infeasible). Velocity out (m/s).
OrcaSolveReport solve_orca_lp(std::span<const OrcaLine> lines, std::size_t hard_lines, double v_max_mps,
                              OrcaVec2 preferred_mps, std::span<OrcaLine> scratch, OrcaVec2& out);

/// New velocities for all robots (m/s, world frame), allocation-free. positions: (x1, y1, ...,
/// xN, yN) (m); radii_m: N (m); velocities: the current ones, 2N (m/s); preferred: 2N (m/s);
/// obstacle_values: s_w(x_i) at index i W + w (> 0 free); obstacle_gradients: its gradient at
/// 2 (i W + w) (per m, oriented); period_s: control period (s, the horizon of overlapping pairs);
/// out: 2N (m/s, may not alias the inputs). Throws std::invalid_argument on mismatched sizes.
OrcaResult orca_velocities(const OrcaLpSettings& settings, std::span<const double> positions,
                           std::span<const double> radii_m, std::span<const double> velocities,
                           std::span<const double> preferred, std::span<const double> obstacle_values,
                           std::span<const double> obstacle_gradients, double period_s, OrcaWorkspace& workspace,
                           std::span<double> out);

}  // namespace hybridnav::controller
