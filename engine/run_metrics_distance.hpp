#pragma once
// The verdict in metres: how far each robot's point P is from its target set, to first order,
// whatever constant the scenario multiplies its polynomials by (docs/outputs.md, "Convergence").

#include "controller/compiled_polynomials.hpp"

#include <cstddef>
#include <span>
#include <vector>

namespace hybridnav::engine {

/// Stands for the distance where a target row's gradient vanishes off its zero set (m): a point
/// there (a robot at its circle's centre) is not near the set, and a run file holds no infinity.
inline constexpr double kUndefinedTargetDistanceM = 1e6;

/// The first-order distances of the points P to the target rows' zero sets. For row r,
///   d_r(x) = |p_r(x)| / max_i |grad_{x_i} p_r(x)|   (m),
/// the distance the robot with the largest gradient block would move to reach p_r = 0 to first
/// order: |p|/|grad p| for a robot's own curve, the distance error for a formation distance
/// |x_l - x_f|^2 - d^2. Multiplying p_r by any constant leaves d_r unchanged. Robot i's distance is
/// the largest d_r over the rows whose gradient has a nonzero block of robot i anywhere (its
/// Jacobian pattern), 0 for a robot no row involves.
class TargetDistance {
 public:
  /// p: the target polynomials over x = (x1, y1, ..., xN, yN).
  TargetDistance(const controller::CompiledPolynomials& p, std::size_t n_agents);

  /// Fills per_robot (size N) at the positions x (m); returns the largest (0 without rows).
  /// Allocates nothing.
  double measure(std::span<const double> x, std::span<double> per_robot);
  /// The 0-based robot with the largest distance at the last measure().
  std::size_t farthest_robot() const { return farthest_; }
  /// p_r(x) at the last measure() (the polynomials' own units).
  std::span<const double> row_values() const { return values_; }
  /// The distance of each row at the last measure() (m).
  std::span<const double> row_distances() const { return row_distance_; }

 private:
  const controller::CompiledPolynomials& p_;
  std::size_t n_agents_;
  std::vector<double> values_, jacobian_, row_distance_, block_norm2_;
  std::size_t farthest_{0};
};

}  // namespace hybridnav::engine
