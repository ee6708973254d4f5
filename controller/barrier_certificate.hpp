#pragma once
// The Robotarium's single-integrator barrier certificates: each tick, the velocities closest to
// the nominal ones that keep every pair of robots apart, every robot out of the obstacles and
// every robot under the speed limit,
//
//   minimise |u - u_nom|^2 over u = (u_1x, u_1y, ..., u_Nx, u_Ny) (m/s, world frame)
//   subject to  -2 (x_i - x_j)^T (u_i - u_j) <= gamma h_ij^3,  h_ij = |x_i - x_j|^2 - r^2  (i < j)
//               grad s_w(x_i) . u_i >= -gamma s_w(x_i)^3          (each robot i, obstacle w)
//               n_k . u_i <= v_max cos(pi/8),  n_k = (cos(k pi/4 + pi/8), sin(k pi/4 + pi/8))
//                                                                  (each robot i, k = 0..7).
//
// The speed limit: the Robotarium bounds |u_i| <= v_max by rescaling; a QP needs linear rows, so
// each u_i is kept in the regular octagon whose 8 faces lie at distance v_max cos(pi/8) from the
// origin. The octagon is inscribed in the disc of radius v_max (its vertices, on the axes and the
// diagonals, are at distance v_max): every feasible u_i has |u_i| <= v_max, and speeds up to
// v_max cos(pi/8) = 0.924 v_max are allowed in every direction.
//
// The solver is the dual active-set method of Goldfarb and Idnani (Math. Programming 27, 1983)
// specialised to this problem, written here rather than taken from a QP library because
//  - nothing else is needed: no Debian package to depend on, and no translation of the problem
//    into a library's dense or CSC format each tick;
//  - the structure makes it cheap: the Hessian is the identity (the unconstrained minimum is
//    u_nom itself, no factorisation of H), each row touches one or two robots (Gram entries
//    a_k . a_l are O(1) sparse products), and rows that no speed-feasible u can violate (for
//    spread-out robots, almost all pair rows: gamma h^3 > 4 |x_i - x_j| v_max) are dropped
//    before the first iteration, so the per-iteration scan only visits rows that can matter;
//  - all buffers live in a workspace sized once by (N, W): a call never allocates;
//  - it returns the exact KKT point of its final active set: the multipliers are recomputed
//    from the Cholesky factor of the active rows' Gram matrix A_S A_S^T (with one step of
//    iterative refinement) and u = u_nom - A_S^T lambda_S, so stationarity holds to rounding.
//
// Method: rows are scaled to unit norm. Start at u = u_nom with no active rows; repeatedly pick
// the most violated row p and move along the projection z of its normal onto the complement of
// the active rows' span, raising its multiplier; an active row whose multiplier would become
// negative is dropped first (partial step); when z vanishes (the new row depends on the active
// ones, |z| <= dependence_tolerance) only the multipliers move, dropping a row, and if none can
// drop the problem is infeasible. The active rows stay linearly independent, so at most 2N of
// them are active; the Gram matrix's Cholesky factor is updated (one row added, or one row
// removed and re-triangularised by Givens rotations) rather than refactored.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace hybridnav::controller {

/// How a barrier-certificate QP ended.
enum class QpStatus {
  Solved,          ///< u is the optimum (KKT to rounding; result.max_violation <= tolerance)
  Infeasible,      ///< no u satisfies all rows (proved by a dependent violated row)
  IterationLimit,  ///< max_iterations add/drop steps without reaching the optimum
  InvalidInput,    ///< a position, nominal velocity, obstacle value or gradient is not finite
  Inaccurate,      ///< the active set was found but the final point misses the tolerance (nearly dependent rows)
};

/// Printable name of a status ("solved", "infeasible", "iteration_limit", "invalid_input", "inaccurate").
const char* to_string(QpStatus status);

/// How the speed octagon sits: both are inscribed in the disc |u_i| <= v_max, with faces at
/// distance v_max cos(pi/8); hybridnav's has its vertices on the axes and the diagonals, the
/// Robotarium's (rps's create_si_barrier_certificate_with_boundary) its face normals there, the
/// same octagon turned by 22.5 degrees.
enum class SpeedOctagon {
  VerticesOnAxes,  ///< normals (cos(k pi/4 + pi/8), sin(k pi/4 + pi/8)) (hybridnav)
  FacesOnAxes,     ///< normals (cos(k pi/4), sin(k pi/4)) (rps)
};

/// Which steps turn the nominal into (v, w) around the QP (BarrierCertificateController;
/// docs/baselines.md compares them). The solver itself does not read it.
enum class BarrierPipeline {
  Hybridnav,           ///< nominal scaled uniformly, barrier on P, (26), uniform output scaling
  Robotarium,          ///< rps's si_barriers example: all at the axle midpoint, wheels thresholded
  RobotariumUnicycle,  ///< rps's uni_barriers example: create_uni_barrier_certificate_with_boundary
};

/// Parameters of the barrier certificate and of its solver.
struct BarrierCertificateSettings {
  double gamma{100.0};           ///< barrier gain (1/(m^4 s) for the pair barrier h in m^2)
  double safety_radius_m{0.15};  ///< r: pairs are kept at |x_i - x_j| >= r (m)
  double max_speed_mps{0.2};     ///< v_max: radius of the disc the speed octagon is inscribed in (m/s)
  SpeedOctagon octagon{SpeedOctagon::VerticesOnAxes};
  // The pipeline around the QP (read by BarrierCertificateController only):
  BarrierPipeline pipeline{BarrierPipeline::Hybridnav};
  double nominal_limit_mps{0.15};  ///< robotarium pipelines: each robot's nominal clipped to this norm (m/s)
  /// robotarium pipelines: the boundary rows' rectangle is the arena grown by this (m); unset: 0.1
  /// for robotarium (rps's example passes [-1.7, 1.7, -1.1, 1.1]), 0 for robotarium_unicycle.
  std::optional<double> boundary_margin_m;
  double projection_distance_m{0.03};  ///< robotarium_unicycle: the projection distance d (m)
  int max_iterations{0};               ///< add/drop steps per call; 0: 20 (2N) + 100
  double tolerance{1e-12};             ///< primal tolerance on unit-normalised rows (m/s), times max(1, |u_nom|_inf)
  double dependence_tolerance{1e-9};   ///< a unit row within this distance of the active rows' span counts as dependent
};

/// The number of speed faces per robot (the octagon).
inline constexpr std::size_t kSpeedFaces = 8;

// Constraint numbering (used by BarrierCertificateWorkspace::active()): first the pair rows in
// the order (0,1), (0,2), ..., (0,N-1), (1,2), ..., (N-2,N-1); then the obstacle rows, robot i and
// obstacle w at P + i W + w; then the speed rows, robot i and face k at P + N W + 8 i + k.

/// The number of pair rows, N (N - 1) / 2.
inline constexpr std::size_t barrier_pair_count(std::size_t robots) { return robots * (robots - (robots > 0)) / 2; }

/// The index of the pair row (i, j), i < j < robots.
inline constexpr std::size_t barrier_pair_index(std::size_t i, std::size_t j, std::size_t robots) {
  return i * robots - i * (i + 1) / 2 + (j - i - 1);
}

/// The index of the obstacle row of robot i and obstacle w.
inline constexpr std::size_t barrier_obstacle_index(std::size_t i, std::size_t w, std::size_t robots,
                                                    std::size_t obstacles) {
  return barrier_pair_count(robots) + i * obstacles + w;
}

/// The index of the speed row of robot i and face k (0..7).
inline constexpr std::size_t barrier_speed_index(std::size_t i, std::size_t k, std::size_t robots,
                                                 std::size_t obstacles) {
  return barrier_pair_count(robots) + robots * obstacles + kSpeedFaces * i + k;
}

/// The total number of rows: pairs, obstacle rows and speed rows.
inline constexpr std::size_t barrier_constraint_count(std::size_t robots, std::size_t obstacles) {
  return barrier_pair_count(robots) + robots * obstacles + kSpeedFaces * robots;
}

/// The unit outward normal of speed face k (0..7): (cos(k pi/4 + pi/8), sin(k pi/4 + pi/8)),
/// or (cos(k pi/4), sin(k pi/4)) for SpeedOctagon::FacesOnAxes.
void speed_face_normal(std::size_t k, double& nx, double& ny, SpeedOctagon octagon = SpeedOctagon::VerticesOnAxes);

/// The right-hand side of every speed row, v_max cos(pi/8) (m/s).
double speed_face_offset(const BarrierCertificateSettings& settings);

/// Scales each robot's velocity in u (m/s, world frame, 2 per robot) radially into the speed
/// octagon (unchanged if already inside), as the Robotarium scales the nominal to the speed
/// limit before the QP. Optional: the caller decides. Never allocates.
void clamp_to_speed_limit(const BarrierCertificateSettings& settings, std::span<double> u);

/// An active row after a call: its number (see above) and its multiplier lambda >= 0 for the
/// row as written in the problem statement (not normalised), so that
/// u - u_nom + sum_active lambda a_row = 0.
struct ActiveConstraint {
  std::size_t index{0};
  double multiplier{0.0};
};

/// What one call produced besides u.
struct BarrierCertificateResult {
  QpStatus status{QpStatus::Solved};
  int iterations{0};                  ///< add and drop steps taken
  std::size_t active_constraints{0};  ///< rows in the final active set
  std::size_t candidate_rows{0};      ///< rows kept after dropping those no speed-feasible u violates
  double max_violation{0.0};          ///< max over candidate rows of (a u - b) / |a| at the returned u (m/s)
};

/// Preallocated buffers for barrier_certificate, sized for a number of robots and obstacles.
class BarrierCertificateWorkspace {
 public:
  /// Buffers for `robots` robots and `obstacles` obstacles (the only allocations).
  BarrierCertificateWorkspace(std::size_t robots, std::size_t obstacles);

  std::size_t robots() const { return robots_; }
  std::size_t obstacles() const { return obstacles_; }

  /// The active rows and their multipliers after the last call (empty after InvalidInput).
  std::span<const ActiveConstraint> active() const { return {active_out_.data(), active_out_count_}; }

 private:
  /// One row a . u <= b, scaled to |a| = 1: coefficients (ax, ay) on robot ra and, for a pair
  /// row, (-ax, -ay) on robot rb.
  struct Row {
    std::uint32_t ra{0};
    std::uint32_t rb{0};
    bool pair{false};
    double ax{0.0};
    double ay{0.0};
    double b{0.0};
    double norm{1.0};  ///< |a| of the unscaled row
    std::size_t index{0};
  };

  std::size_t robots_;
  std::size_t obstacles_;
  std::vector<Row> rows_;  ///< candidate rows (capacity: every row)
  std::size_t row_count_{0};
  std::vector<unsigned char> is_active_;  ///< per candidate row
  std::vector<std::uint32_t> active_;     ///< candidate row of each active row (order of the factor)
  std::size_t active_count_{0};
  std::vector<double> lambda_;  ///< multipliers of the active rows (unit rows)
  std::vector<double> factor_;  ///< lower Cholesky factor of the active Gram matrix, row-major, stride 2N
  std::vector<double> u_nom_, u_, z_, c_, y_, w_, dw_;
  std::vector<ActiveConstraint> active_out_;
  std::size_t active_out_count_{0};

  friend struct BarrierCertificateSolver;
};

/// Solves the barrier-certificate QP for N = workspace.robots() robots and W =
/// workspace.obstacles() obstacles: positions (x1, y1, ..., xN, yN) (m, world frame),
/// u_nominal (2N, m/s, world), obstacle_values[i W + w] = s_w(x_i) (> 0 in free space),
/// obstacle_gradients[(i W + w) 2 + {0, 1}] = grad s_w(x_i) (already oriented), u out (2N, m/s,
/// world; may alias u_nominal). Never allocates.
///
/// Throws std::invalid_argument if a span has the wrong size or the settings are invalid
/// (gamma, v_max or the tolerances not positive and finite, r negative): programming errors.
/// Non-finite data is a runtime condition instead: status InvalidInput and u = 0.
/// On Infeasible or IterationLimit u is still defined and finite: the last iterate (the
/// minimiser over the rows then active) scaled radially into the speed octagon; on Inaccurate it
/// is the final point as is. max_violation says how far u is from feasible. Never NaN, never a
/// zero reported as Solved.
BarrierCertificateResult barrier_certificate(const BarrierCertificateSettings& settings,
                                             std::span<const double> positions, std::span<const double> u_nominal,
                                             std::span<const double> obstacle_values,
                                             std::span<const double> obstacle_gradients,
                                             BarrierCertificateWorkspace& workspace, std::span<double> u);

/// The same with a gain factor per obstacle row: grad s_w(x_i) . u_i >= -c_w gamma s_w(x_i)^3,
/// obstacle_gains[w] = c_w > 0 (W values; the Robotarium's boundary rows have c = 0.4).
BarrierCertificateResult barrier_certificate(const BarrierCertificateSettings& settings,
                                             std::span<const double> positions, std::span<const double> u_nominal,
                                             std::span<const double> obstacle_values,
                                             std::span<const double> obstacle_gradients,
                                             std::span<const double> obstacle_gains,
                                             BarrierCertificateWorkspace& workspace, std::span<double> u);

}  // namespace hybridnav::controller
