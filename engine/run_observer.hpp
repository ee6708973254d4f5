#pragma once
// What watches a run from outside without changing it (a live view, a recorder, the progress line,
// an estimator's log): every control tick and every output sample, in both modes.

#include "controller/controller.hpp"
#include "engine/run_summary.hpp"

#include <cstdint>
#include <span>

namespace hybridnav::robots {
class PhysicsWorld;
}

namespace hybridnav::engine {

struct PhysicsCounters;

/// One control tick as observers see it (valid during the call only). Seen after the command is
/// decided and actuated and before the motion over the tick; the final tick has no command.
struct RunTick {
  RunMode mode{RunMode::Physics};
  std::uint64_t tick{0};
  double t_s{0.0};
  bool last{false};                            ///< the final tick: sensed and logged, no command
  std::span<const double> positions;           ///< true P (x1, y1, ...) (m, world frame)
  std::span<const double> headings;            ///< true theta (rad; kinematic points: direction of travel)
  std::span<const double> axles;               ///< true axle midpoints (m; physics, kinematic robotarium; else empty)
  std::span<const double> measured_positions;  ///< what the controller read (m): the sense step's output
  std::span<const double> measured_headings;   ///< (rad)
  const controller::ControllerCommand* command{nullptr};  ///< the tick's command (last: the previous one)
  const controller::ControllerState* state{nullptr};
  const robots::PhysicsWorld* world{nullptr};  ///< physics only (nullptr in kinematic mode)
  const PhysicsCounters* counters{nullptr};    ///< physics only: the run's counters up to this tick
};

/// One output sample: a time of trajectory.csv (valid during the call only). In a stepped run
/// (physics, sampled kinematic) it follows the on_tick of the same tick; the continuous kinematic
/// loop has no ticks and only samples.
struct RunSample {
  RunMode mode{RunMode::Physics};
  double t_s{0.0};
  bool last{false};                   ///< the run's final sample
  std::span<const double> positions;  ///< P (x1, y1, ...) (m, world frame)
  std::span<const double> headings;   ///< heading as trajectory.csv's theta_rad (rad)
  double V{0.0};                      ///< the Lyapunov value at the last observation
  const RunTick* tick{nullptr};       ///< the tick of this sample (nullptr in the continuous loop)
};

/// Sees a run (both modes). Called on the run's thread; throwing RunAborted stops the run.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  /// Every control tick (physics, sampled kinematic).
  virtual void on_tick(const RunTick&) {}
  /// Every output sample (the rows of trajectory.csv).
  virtual void on_sample(const RunSample&) {}
};

}  // namespace hybridnav::engine
