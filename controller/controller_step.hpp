#pragma once
// The paper's hybrid navigation controller: one control tick as a function
// (model, state, observation) -> (next state, command), and the Controller that runs it.
// The hybrid parameter k is in the state.

#include "controller/command_scaling.hpp"
#include "controller/controller.hpp"
#include "controller/hybrid_jump.hpp"
#include "controller/navigation_field.hpp"

#include <memory>
#include <span>
#include <vector>

namespace hybridnav::controller {

/// The hybrid state at t = 0: k = k(0), no jumps yet.
ControllerState initial_controller_state(const NavigationModel& model);

/// A command with buffers sized for model.
ControllerCommand make_command(const NavigationModel& model);

/// Scratch space for controller_step.
struct ControllerWorkspace : ControllerScratch {
  explicit ControllerWorkspace(const NavigationModel& model) : field(model) {}
  FieldWorkspace field;
};

/// One tick: jump if (x, k) is in D (after the dwell time), then f(x, k), (26) and the uniform
/// scaling. next may be the same object as state. Allocates nothing when next and command were
/// made for this model.
void controller_step(const NavigationModel& model, const CommandScaling& scaling, const ControllerState& state,
                     const ControllerObservation& observation, ControllerState& next, ControllerCommand& command,
                     ControllerWorkspace& workspace);

/// Speeds below this count as stopped (m/s): 0.1 mm/s.
inline constexpr double kStallSpeed_mps = 1e-4;

/// The robots have stopped although the task asks them to move: the fastest speed is below
/// kStallSpeed_mps while V > 1e-6 (not at the target set) or a patrol along g is requested
/// (some chi nonzero). Typically gamma1 b^2 -> 0 freezing the field (NOTES.md).
bool is_stalled(const NavigationModel& model, const FieldEvaluation& eval, std::span<const double> k,
                double max_speed_mps);

/// The jump decision at the initial state alone (D is closed: a state can start in it).
bool starts_in_jump_set(const NavigationModel& model, std::span<const double> x0, ControllerWorkspace& workspace);

/// The hybrid controller behind the Controller interface: controller_step on its model.
class HybridController final : public Controller {
 public:
  HybridController(std::shared_ptr<const NavigationModel> model, CommandScaling scaling)
      : model_(std::move(model)), scaling_(scaling) {}
  ControllerType type() const override { return ControllerType::Hybrid; }
  const NavigationModel& model() const override { return *model_; }
  const CommandScaling& scaling() const { return scaling_; }
  ControllerState initial_state() const override { return initial_controller_state(*model_); }
  std::unique_ptr<ControllerScratch> make_scratch() const override {
    return std::make_unique<ControllerWorkspace>(*model_);
  }
  void step(const ControllerState& state, const ControllerObservation& observation, ControllerState& next,
            ControllerCommand& command, ControllerScratch& scratch) const override {
    controller_step(*model_, scaling_, state, observation, next, command, static_cast<ControllerWorkspace&>(scratch));
  }

 private:
  std::shared_ptr<const NavigationModel> model_;
  CommandScaling scaling_;
};

}  // namespace hybridnav::controller
