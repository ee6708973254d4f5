#pragma once
// The one quantile routine of the project (render/'s box plots, campaign tables in
// engine/campaigns/): linear interpolation between order statistics (R's type 7, numpy's default).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <vector>

namespace hybridnav::common {

/// The q-quantile (0 <= q <= 1) of values sorted ascending; throws std::invalid_argument when empty.
inline double quantile_sorted(std::span<const double> sorted, double q) {
  if (sorted.empty()) throw std::invalid_argument("quantile of an empty sample");
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  if (lo + 1 >= sorted.size()) return sorted.back();
  const double frac = pos - static_cast<double>(lo);
  return frac == 0.0 ? sorted[lo] : sorted[lo] + frac * (sorted[lo + 1] - sorted[lo]);
}

/// The finite values of a sample (NaN and infinities dropped), sorted ascending: what quantile_sorted takes.
inline std::vector<double> sorted_finite(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double x) { return !std::isfinite(x); }), values.end());
  std::sort(values.begin(), values.end());
  return values;
}

}  // namespace hybridnav::common
