#include "engine/run_metrics_distance.hpp"

#include <algorithm>
#include <cmath>

namespace hybridnav::engine {

TargetDistance::TargetDistance(const controller::CompiledPolynomials& p, std::size_t n_agents)
    : p_(p),
      n_agents_(n_agents),
      values_(p.size()),
      jacobian_(p.jacobian_nnz()),
      row_distance_(p.size()),
      block_norm2_(p.size() * n_agents) {}

double TargetDistance::measure(std::span<const double> x, std::span<double> per_robot) {
  std::fill(per_robot.begin(), per_robot.end(), 0.0);
  farthest_ = 0;
  if (p_.size() == 0) return 0.0;
  p_.evaluate(x, values_, jacobian_);
  std::fill(block_norm2_.begin(), block_norm2_.end(), 0.0);
  const auto rows = p_.jacobian_rows();
  const auto cols = p_.jacobian_cols();
  for (std::size_t k = 0; k < jacobian_.size(); ++k) {
    block_norm2_[rows[k] * n_agents_ + cols[k] / 2] += jacobian_[k] * jacobian_[k];
  }
  for (std::size_t r = 0; r < values_.size(); ++r) {
    const double* block = &block_norm2_[r * n_agents_];
    const double largest = std::sqrt(*std::max_element(block, block + n_agents_));
    const double value = std::abs(values_[r]);
    double d = value == 0.0 ? 0.0 : value / largest;
    if (!(d < kUndefinedTargetDistanceM)) d = kUndefinedTargetDistanceM;  // zero gradient, overflow or NaN
    row_distance_[r] = d;
  }
  for (std::size_t k = 0; k < rows.size(); ++k) {
    double& robot = per_robot[cols[k] / 2];
    robot = std::max(robot, row_distance_[rows[k]]);
  }
  double largest = 0.0;
  for (std::size_t i = 0; i < per_robot.size(); ++i) {
    if (per_robot[i] > largest) {
      largest = per_robot[i];
      farthest_ = i;
    }
  }
  return largest;
}

}  // namespace hybridnav::engine
