#include "controller/external_controller.hpp"

#include <algorithm>

namespace hybridnav::controller {

namespace {

struct ExternalScratch : ControllerScratch {
  explicit ExternalScratch(const NavigationModel& model) : field(model) {}
  FieldWorkspace field;
};

}  // namespace

ControllerState ExternalController::initial_state() const {
  ControllerState s;
  s.k = model_->initial_k();
  return s;
}

std::unique_ptr<ControllerScratch> ExternalController::make_scratch() const {
  return std::make_unique<ExternalScratch>(*model_);
}

void ExternalController::step(const ControllerState& state, const ControllerObservation& obs, ControllerState& next,
                              ControllerCommand& cmd, ControllerScratch& scratch) const {
  auto& ws = static_cast<ExternalScratch&>(scratch);
  if (&next != &state) next = state;
  cmd.field = evaluate_field(*model_, obs.positions, state.k, ws.field);
  std::fill(cmd.u.begin(), cmd.u.end(), 0.0);
  std::fill(cmd.unicycle.begin(), cmd.unicycle.end(), UnicycleCommand{});
  cmd.log_scale = 0.0;
  cmd.jumped = false;
  cmd.xi_empty = false;
  cmd.max_speed_mps = 0.0;
  cmd.stalled = false;
  cmd.safety = SafetyStatus::NotUsed;
  cmd.active_constraints = 0;
  cmd.fallback_robots = 0;
  cmd.solver_iterations = 0;
}

}  // namespace hybridnav::controller
