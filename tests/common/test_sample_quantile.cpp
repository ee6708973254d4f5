// common/sample_quantile: R's type 7 (numpy's default) quantiles of a sorted sample.

#include "common/sample_quantile.hpp"

#include <catch2/catch.hpp>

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
