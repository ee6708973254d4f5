#pragma once
// The built-in controller's decision for the current tick of a run stepped from outside
// (PhysicsRunStepper, KinematicRunStepper): decided on request, kept pending, adopted by the next
// step, so that a caller may look at the wheel speeds before choosing its own.

#include "controller/controller.hpp"
#include "controller/unicycle.hpp"
#include "engine/stepped_run.hpp"
#include "worlds/scenario.hpp"

#include <span>
#include <vector>

namespace hybridnav::engine {

class PendingDecision {
 public:
  PendingDecision(const worlds::Scenario& scenario, const controller::Controller& controller);

  /// The controller's wheel speeds (rad/s, before saturation) at these poses (P in m, headings in
  /// rad) of run's current tick; its new state and command stay pending. Decided on copies of the
  /// run's state and of base (fields a controller leaves alone keep their values): a throw leaves
  /// the pending decision as it was. std::logic_error when the run has finished.
  std::span<const controller::WheelSpeeds> decide(SteppedRun& run, std::span<const double> positions,
                                                  std::span<const double> headings,
                                                  const controller::ControllerCommand& base);
  /// Hands a pending decision to run (SteppedRun::adopt_decision); whether there was one.
  bool adopt(SteppedRun& run);
  /// Forgets the decision (the step that followed took it, or chose other commands).
  void clear() { pending_ = false; }

  bool pending() const { return pending_; }
  /// The pending (or last) decision's command and wheel speeds (rad/s).
  const controller::ControllerCommand& command() const { return cmd_; }
  std::span<const controller::WheelSpeeds> wheels() const { return wheels_; }

 private:
  const worlds::Scenario& s_;
  controller::ControllerState state_;
  controller::ControllerCommand cmd_;
  std::vector<controller::WheelSpeeds> wheels_;
  bool pending_{false};
};

/// Wheel speeds (rad/s) of each robot's (v, w) (m/s, rad/s), with its own wheel radius and axle.
void unicycle_to_wheel_speeds(const worlds::Scenario& scenario, std::span<const controller::UnicycleCommand> commands,
                              std::span<controller::WheelSpeeds> wheels);

}  // namespace hybridnav::engine
