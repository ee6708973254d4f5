#include "engine/run_clock.hpp"

#include <cstdio>

namespace hybridnav::engine {

RunClock::RunClock(const RunSettings& settings)
    : settings_(settings), start_(std::chrono::steady_clock::now()), last_print_(start_) {}

double RunClock::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void RunClock::check(double t, double t_end, double V, std::uint64_t jumps) {
  if (settings_.cancel && settings_.cancel->load(std::memory_order_relaxed)) throw RunAborted("cancelled");
  if ((++calls_ & 63u) != 0) return;
  const auto now = std::chrono::steady_clock::now();
  const double wall = std::chrono::duration<double>(now - start_).count();
  if (settings_.wall_time_limit_s > 0 && wall > settings_.wall_time_limit_s) {
    throw RunAborted("time limit of " + std::to_string(settings_.wall_time_limit_s) +
                     " s exceeded at t = " + std::to_string(t) + " s");
  }
  if (settings_.progress && std::chrono::duration<double>(now - last_print_).count() > 0.25) {
    last_print_ = now;
    std::fprintf(stderr, "\r  t = %8.2f / %.2f s   V = %9.3e   jumps %llu   %5.1fx real time   ", t, t_end, V,
                 static_cast<unsigned long long>(jumps), wall > 0 ? t / wall : 0.0);
    std::fflush(stderr);
    printed_ = true;
  }
}

void RunClock::finish() {
  if (printed_) {
    std::fprintf(stderr, "\n");
    printed_ = false;
  }
}

}  // namespace hybridnav::engine
