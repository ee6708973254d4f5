#pragma once
// Wall-clock bookkeeping of a run: the progress line on stderr, the time limit and cancellation.

#include "engine/run_settings.hpp"

#include <chrono>
#include <cstdint>

namespace hybridnav::engine {

/// Checks limits and prints progress at most every 0.25 s of wall time.
class RunClock {
 public:
  explicit RunClock(const RunSettings& settings);
  /// Throws RunAborted when cancelled or past the time limit; prints the progress line.
  void check(double sim_t_s, double sim_end_s, double V, std::uint64_t jumps);
  /// Ends the progress line.
  void finish();
  /// Wall seconds since construction.
  double elapsed_s() const;

 private:
  const RunSettings& settings_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  std::uint32_t calls_{0};
  bool printed_{false};
};

}  // namespace hybridnav::engine
