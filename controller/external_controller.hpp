#pragma once
// controller.type: external. The robots are commanded from outside (the Python Simulation, the
// hybridnav.robotarium facade): the scenario needs no patrol or formation, and the built-in
// controller, when asked anyway (`hybridnav run`, controller_command), commands every robot to
// stand still. Its command still carries the barrier's field at the observation (collisions,
// log b), so the loops log and judge an externally driven run as any other.

#include "controller/controller.hpp"
#include "controller/navigation_field.hpp"

#include <memory>

namespace hybridnav::controller {

/// The controller of externally driven robots: zero velocity for every robot, every tick.
class ExternalController final : public Controller {
 public:
  explicit ExternalController(std::shared_ptr<const NavigationModel> model) : model_(std::move(model)) {}
  ControllerType type() const override { return ControllerType::External; }
  const NavigationModel& model() const override { return *model_; }
  ControllerState initial_state() const override;
  std::unique_ptr<ControllerScratch> make_scratch() const override;
  /// Writes (v, w) = (0, 0) and u = 0 for every robot, and the field at the observation with k(0).
  void step(const ControllerState& state, const ControllerObservation& observation, ControllerState& next,
            ControllerCommand& command, ControllerScratch& scratch) const override;

 private:
  std::shared_ptr<const NavigationModel> model_;
};

}  // namespace hybridnav::controller
