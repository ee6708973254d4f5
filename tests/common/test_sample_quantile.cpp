// common/sample_quantile: R's type 7 (numpy's default) quantiles of a sorted sample.

#include "common/sample_quantile.hpp"

#include <catch2/catch.hpp>

#include <limits>
#include <stdexcept>
#include <vector>

using hybridnav::common::quantile_sorted;

TEST_CASE("quantiles interpolate linearly between order statistics", "[quantile]") {
  const std::vector<double> v{1.0, 2.0, 3.0, 4.0};
  CHECK(quantile_sorted(v, 0.0) == 1.0);
  CHECK(quantile_sorted(v, 0.5) == Approx(2.5));  // position 1.5
  CHECK(quantile_sorted(v, 0.1) == Approx(1.3));  // position 0.3
  CHECK(quantile_sorted(v, 1.0) == 4.0);
  const std::vector<double> one{7.0};
  CHECK(quantile_sorted(one, 0.9) == 7.0);
  CHECK_THROWS_AS(quantile_sorted(std::vector<double>{}, 0.5), std::invalid_argument);
}

TEST_CASE("sorted_finite drops NaN and infinities and sorts the rest", "[quantile]") {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> v =
      hybridnav::common::sorted_finite({3.0, std::numeric_limits<double>::quiet_NaN(), -inf, 1.0, inf, 2.0});
  CHECK(v == std::vector<double>{1.0, 2.0, 3.0});
  CHECK(hybridnav::common::sorted_finite({}).empty());
}
