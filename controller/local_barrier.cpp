#include "controller/local_barrier.hpp"

#include <algorithm>
#include <limits>

namespace hybridnav::controller {

NeighborGrid::NeighborGrid(std::size_t n_agents)
    : n_(n_agents), max_cells_(4 * n_agents + 16), cell_of_(n_agents), order_(n_agents), start_(4 * n_agents + 17) {}

void NeighborGrid::build(std::span<const double> x, double cell_m) {
  double xmin = std::numeric_limits<double>::infinity(), ymin = xmin;
  double xmax = -xmin, ymax = -xmin;
  bool finite = true;
  for (std::size_t i = 0; i < n_; ++i) {
    const double px = x[2 * i], py = x[2 * i + 1];
    finite = finite && std::isfinite(px) && std::isfinite(py);
    xmin = std::min(xmin, px);
    xmax = std::max(xmax, px);
    ymin = std::min(ymin, py);
    ymax = std::max(ymax, py);
  }
  double cell = cell_m > 0 ? cell_m : 1.0;
  nx_ = ny_ = 1;
  if (finite && n_ > 0) {
    // Grow the cells until the grid fits its buffer (a team spread far beyond its interaction
    // distance); cells only get wider, so no near pair is lost.
    for (;;) {
      const double fx = std::floor((xmax - xmin) / cell) + 1.0;
      const double fy = std::floor((ymax - ymin) / cell) + 1.0;
      if (fx * fy <= static_cast<double>(max_cells_)) {
        nx_ = static_cast<std::uint32_t>(fx);
        ny_ = static_cast<std::uint32_t>(fy);
        break;
      }
      cell *= std::max(1.5, std::sqrt(fx * fy / static_cast<double>(max_cells_)));
    }
  }
  const std::size_t cells = static_cast<std::size_t>(nx_) * ny_;
  std::fill_n(start_.begin(), cells + 1, 0u);
  for (std::size_t i = 0; i < n_; ++i) {
    std::uint32_t c = 0;
    if (nx_ * ny_ > 1) {
      const auto cx = std::min<std::uint32_t>(static_cast<std::uint32_t>((x[2 * i] - xmin) / cell), nx_ - 1);
      const auto cy = std::min<std::uint32_t>(static_cast<std::uint32_t>((x[2 * i + 1] - ymin) / cell), ny_ - 1);
      c = cy * nx_ + cx;
    }
    cell_of_[i] = c;
    ++start_[c + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  // Counting sort: order_ lists the robots cell by cell (start_ is restored afterwards).
  for (std::size_t i = 0; i < n_; ++i) order_[start_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  for (std::size_t c = cells; c > 0; --c) start_[c] = start_[c - 1];
  start_[0] = 0;
}

}  // namespace hybridnav::controller
