#pragma once
// Seeded random streams, the project's one random-number idiom: one stream per noise source (or
// sample), all derived from the run's single seed, so that a run replays bit for bit, on any C++
// library, and streams stay independent of each other (no global state, no <random> engines).

#include <cmath>
#include <cstdint>
#include <string_view>

namespace hybridnav::common {

/// The finalizer of splitmix64 (Steele, Lea, Flood 2014; Vigna's splitmix64.c).
inline std::uint64_t splitmix64_mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// One step of splitmix64: advances state by the golden gamma and returns the mixed value.
inline std::uint64_t splitmix64(std::uint64_t& state) { return splitmix64_mix(state += 0x9E3779B97F4A7C15ULL); }

/// 64-bit FNV-1a hash of a name.
inline std::uint64_t fnv1a64(std::string_view text) {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001B3ULL;
  }
  return h;
}

/// The seed of the stream called name (e.g. "pose/3") of a run with seed run_seed.
inline std::uint64_t stream_seed(std::uint64_t run_seed, std::string_view name) {
  std::uint64_t s = run_seed ^ fnv1a64(name);
  splitmix64(s);
  return splitmix64(s);
}

/// Standard normal draws from xoshiro256** (Blackman, Vigna) by the Box-Muller transform; the
/// output depends only on the seed, not on the C++ library.
class GaussianStream {
 public:
  explicit GaussianStream(std::uint64_t seed) {
    for (auto& w : s_) w = splitmix64(seed);
  }

  /// A uniform double in (0, 1].
  double uniform() { return (static_cast<double>(next() >> 11) + 1.0) * 0x1.0p-53; }

  /// A uniform integer in [0, n) for n > 0 (by the remainder; the bias, n / 2^64, is negligible).
  std::uint64_t below(std::uint64_t n) { return next() % n; }

  /// A draw from N(0, 1).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2.0 * std::log(uniform()));
    const double a = 2.0 * M_PI * uniform();
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

  /// A draw from N(mean, sigma); sigma == 0 gives mean without consuming the stream.
  double normal(double mean, double sigma) { return sigma == 0.0 ? mean : mean + sigma * normal(); }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  std::uint64_t s_[4];
  double spare_{0.0};
  bool has_spare_{false};
};

}  // namespace hybridnav::common
