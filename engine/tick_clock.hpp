#pragma once
// The control ticks of a run, written once: tick k is at k T (T = timing.control_period_s); the
// run has whole ticks covering timing.duration_s; trajectory rows are written at every output
// period, at the ticks either side of each snapshot time and at the final tick. The 1e-9 slack
// keeps a duration or time that is a whole number of periods from rounding one tick up or down.

#include "worlds/scenario.hpp"

#include <cstdint>
#include <set>
#include <vector>

namespace hybridnav::engine {

/// The tick arithmetic of one scenario (both modes' stepped runs and their logs use it).
class TickClock {
 public:
  explicit TickClock(const worlds::Scenario& scenario);

  /// The control period T (s).
  double period_s() const { return period_; }
  /// Whole control ticks covering the duration: ceil(duration / T - 1e-9) (400 s at 0.033 s: 12122).
  std::uint64_t tick_count() const { return ticks_; }
  /// The simulated time of a tick (s): tick T.
  double time_s(std::uint64_t tick) const { return static_cast<double>(tick) * period_; }
  /// The last tick at or before t (s): floor(t / T + 1e-9).
  std::uint64_t tick_at(double t_s) const;
  /// Ticks between two output rows: round(output_period / T), at least 1.
  std::uint64_t output_every() const { return out_every_; }
  /// Whether tick writes a trajectory row: every output_every(), the snapshot ticks, the final tick.
  bool is_output_tick(std::uint64_t tick) const;

 private:
  double period_{0.0};
  std::uint64_t ticks_{0};
  std::uint64_t out_every_{1};
  std::set<std::uint64_t> snapshot_ticks_;  // tick_at(t) and the next, per snapshot time
};

/// The sample times of the continuous-time kinematic loop (s, sorted, distinct within 1e-9):
/// multiples of the output period, the snapshot times and the end.
std::vector<double> continuous_output_times(const worlds::Scenario& scenario);

}  // namespace hybridnav::engine
