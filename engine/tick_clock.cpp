#include "engine/tick_clock.hpp"

#include <algorithm>
#include <cmath>

namespace hybridnav::engine {

TickClock::TickClock(const worlds::Scenario& s)
    : period_(s.timing.control_period_s),
      ticks_(static_cast<std::uint64_t>(std::ceil(s.timing.duration_s / period_ - 1e-9))),
      out_every_(
          std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(s.timing.output_period_s / period_)))) {
  for (double t : s.snapshots.times_s) {
    const std::uint64_t k = tick_at(t);
    snapshot_ticks_.insert(std::min(k, ticks_));
    snapshot_ticks_.insert(std::min(k + 1, ticks_));
  }
}

std::uint64_t TickClock::tick_at(double t_s) const {
  return static_cast<std::uint64_t>(std::floor(t_s / period_ + 1e-9));
}

bool TickClock::is_output_tick(std::uint64_t tick) const {
  return tick % out_every_ == 0 || tick == ticks_ || snapshot_ticks_.count(tick) != 0;
}

std::vector<double> continuous_output_times(const worlds::Scenario& s) {
  std::vector<double> times;
  const double T = s.timing.duration_s;
  const double dt = s.timing.output_period_s;
  const auto count = static_cast<std::size_t>(std::floor(T / dt + 1e-9));
  for (std::size_t i = 0; i <= count; ++i) times.push_back(static_cast<double>(i) * dt);
  for (double t : s.snapshots.times_s) times.push_back(t);
  times.push_back(T);
  std::sort(times.begin(), times.end());
  std::vector<double> unique;
  for (double t : times) {
    if (t > T) continue;
    if (unique.empty() || t - unique.back() > 1e-9) unique.push_back(t);
  }
  return unique;
}

}  // namespace hybridnav::engine
