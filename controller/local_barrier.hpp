#pragma once
// The local barrier (controller.barrier: local): each oriented factor h enters b through the
// saturation sigma_delta(h) = S(h / delta), with S(t) = t near 0 and exactly 1 for t >= 1, so
// that only factors below their delta cost anything; and the uniform grid that finds the near
// pairs in O(N) per tick for spread-out teams. docs/controller.md, "The local barrier".

#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

namespace hybridnav::controller {

/// S and its first two derivatives at one point.
struct Saturation {
  double value{1.0};
  double d1{0.0};
  double d2{0.0};
};

/// S(t) = t on [0, 1/2]; 1/2 + R(2t - 1) / 2 on [1/2, 1] with R(u) = u + 4u^3 - 7u^4 + 3u^5;
/// 1 for t >= 1. C^2 (S', S'' continuous at 1/2 and 1), increasing on [0, 1), S(0) = 0, S'(0) = 1.
inline Saturation saturation(double t) {
  if (t <= 0.5) return {t, 1.0, 0.0};
  if (t >= 1.0) return {1.0, 0.0, 0.0};
  const double u = 2.0 * t - 1.0;
  const double u2 = u * u;
  const double r = u + u2 * u * (4.0 + u * (-7.0 + 3.0 * u));
  const double r1 = 1.0 + u2 * (12.0 + u * (-28.0 + 15.0 * u));
  const double r2 = u * (24.0 + u * (-84.0 + 60.0 * u));
  return {0.5 + 0.5 * r, r1, 2.0 * r2};
}

/// b per group: the weight y of one near factor (saturation sigma in (0, 1)) on the patrol term of
/// a robot whose patrol velocity is v, the factor's gradient in that robot's coordinates being g:
/// 1 while the patrol opens the factor, sigma^2 once it closes it with approach cosine u >= sigma,
/// a C^1 step between (so a closing patrol moves at most O(sigma) toward contact); sigma^2 for v = 0.
inline double patrol_yield(double sigma, double gx, double gy, double vx, double vy) {
  if (!(sigma < 1.0)) return 1.0;
  const double s2 = sigma * sigma;
  const double dot = gx * vx + gy * vy;  // < 0: the patrol closes the factor
  const double norm = std::sqrt((gx * gx + gy * gy) * (vx * vx + vy * vy));
  if (!(norm > 0.0)) return s2;
  if (dot >= 0.0) return 1.0;
  const double u = -dot / norm;
  const double t = u / sigma;
  if (t >= 1.0) return s2;
  return s2 + (1.0 - s2) * (1.0 - t * t * (3.0 - 2.0 * t));
}

/// b per group with the yield release (local_barrier.yield_release): the weight of one near factor
/// (saturation sigma) on the patrol term of a robot whose net approach cosine is u, the rate at which
/// its patrol closes the factor less the neighbour's credited opening rate, over |grad h| |v|: 1 up
/// to u = sigma / 4 (a gap that has stopped closing lets the robot behind go on at full speed),
/// sigma^2 from u = sigma on, a C^1 step between. Non-increasing in u; u < sigma wherever it is > sigma^2.
inline double release_yield(double sigma, double u) {
  if (!(sigma < 1.0)) return 1.0;
  const double lo = 0.25 * sigma;
  if (u <= lo) return 1.0;
  const double s2 = sigma * sigma;
  if (u >= sigma) return s2;
  const double t = (u - lo) / (sigma - lo);
  return s2 + (1.0 - s2) * (1.0 - t * t * (3.0 - 2.0 * t));
}

/// Passes of each fixed-point iteration of the yield release (docs/controller.md).
inline constexpr int kYieldReleasePasses = 4;

/// The yield release credits a neighbour's opening only between robot groups within this fraction
/// of chi_arrival_distance_m of their targets (arrived: robots still arriving queue and merge as before).
inline constexpr double kReleaseArrivalFraction = 0.02;

/// A uniform grid over the robots' bounding box, rebuilt every tick, whose cells are at least
/// as wide as the largest interaction distance: every pair closer than that lies in the same or
/// adjacent cells. Sized once for N robots; build and the pair scan never allocate.
class NeighborGrid {
 public:
  NeighborGrid() = default;
  /// Buffers for n_agents robots (at most 4 N + 16 cells).
  explicit NeighborGrid(std::size_t n_agents);

  /// Sorts the robots at x = (x1, y1, ..., xN, yN) into cells at least cell_m (m) wide.
  void build(std::span<const double> x, double cell_m);

  /// Calls fn(i, j) once for every pair i < j in the same or adjacent cells (a superset of the
  /// pairs closer than cell_m).
  template <class F>
  void for_each_candidate_pair(F&& fn) const {
    for (std::size_t i = 0; i < n_; ++i) {
      const std::uint32_t c = cell_of_[i];
      const std::uint32_t cx = c % nx_;
      const std::uint32_t cy = c / nx_;
      const std::uint32_t x0 = cx > 0 ? cx - 1 : 0, x1 = cx + 1 < nx_ ? cx + 1 : cx;
      const std::uint32_t y0 = cy > 0 ? cy - 1 : 0, y1 = cy + 1 < ny_ ? cy + 1 : cy;
      for (std::uint32_t yy = y0; yy <= y1; ++yy) {
        for (std::uint32_t xx = x0; xx <= x1; ++xx) {
          const std::uint32_t cell = yy * nx_ + xx;
          for (std::uint32_t k = start_[cell]; k < start_[cell + 1]; ++k) {
            const std::uint32_t j = order_[k];
            if (j > i) fn(i, static_cast<std::size_t>(j));
          }
        }
      }
    }
  }

  std::size_t cells() const { return static_cast<std::size_t>(nx_) * ny_; }

 private:
  std::size_t n_{0};
  std::size_t max_cells_{0};
  std::uint32_t nx_{1}, ny_{1};
  std::vector<std::uint32_t> cell_of_, order_, start_;
};

}  // namespace hybridnav::controller
