// common/random_streams: splitmix64 against its published reference output, and the Gaussian
// stream's replay, independence, ranges and moments.

#include "common/random_streams.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

using hybridnav::common::GaussianStream;
using hybridnav::common::splitmix64;
using hybridnav::common::stream_seed;

TEST_CASE("splitmix64 gives the reference sequence from seed 0", "[random]") {
  // The first outputs of Vigna's splitmix64.c with x = 0.
  std::uint64_t state = 0;
  CHECK(splitmix64(state) == 0xE220A8397B1DCDAFULL);
  CHECK(splitmix64(state) == 0x6E789E6AA1B965F4ULL);
  CHECK(splitmix64(state) == 0x06C45D188009454FULL);
}

TEST_CASE("a stream replays from its seed, and streams of different names differ", "[random]") {
  GaussianStream a(stream_seed(7, "pose/1")), b(stream_seed(7, "pose/1")), c(stream_seed(7, "pose/2"));
  int differ = 0;
  for (int i = 0; i < 100; ++i) {
    const double x = a.normal(), y = b.normal(), z = c.normal();
    CHECK(x == y);
    differ += x != z;
  }
  CHECK(differ == 100);
  CHECK(stream_seed(7, "pose/1") != stream_seed(8, "pose/1"));
}

TEST_CASE("uniform lies in (0, 1], below(n) in [0, n), normal has mean 0 and variance 1", "[random]") {
  GaussianStream g(stream_seed(2023, "test/moments"));
  constexpr int kDraws = 200000;
  double sum = 0.0, sum2 = 0.0, usum = 0.0;
  std::vector<int> counts(7, 0);
  for (int i = 0; i < kDraws; ++i) {
    const double u = g.uniform();
    REQUIRE(u > 0.0);
    REQUIRE(u <= 1.0);
    usum += u;
    const std::uint64_t k = g.below(7);
    REQUIRE(k < 7);
    ++counts[k];
    const double x = g.normal();
    sum += x;
    sum2 += x * x;
  }
  // Tolerances of about 5 standard errors.
  CHECK(std::abs(usum / kDraws - 0.5) < 5 * std::sqrt(1.0 / 12 / kDraws));
  CHECK(std::abs(sum / kDraws) < 5 / std::sqrt(double(kDraws)));
  CHECK(std::abs(sum2 / kDraws - 1.0) < 5 * std::sqrt(2.0 / kDraws));
  for (int c : counts) CHECK(std::abs(c - kDraws / 7.0) < 5 * std::sqrt(kDraws / 7.0));
  GaussianStream h(stream_seed(1, "test/zero-sigma")), h2(stream_seed(1, "test/zero-sigma"));
  CHECK(h.normal(3.0, 0.0) == 3.0);  // sigma 0 consumes nothing
  CHECK(h.normal() == h2.normal());
}
