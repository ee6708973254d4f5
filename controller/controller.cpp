#include "controller/controller.hpp"

namespace hybridnav::controller {

std::string_view to_string(ControllerType type) { return kControllerTypeNames[static_cast<std::size_t>(type)]; }

std::string_view to_string(SafetyStatus status) {
  switch (status) {
    case SafetyStatus::NotUsed:
      return "not_used";
    case SafetyStatus::Solved:
      return "solved";
    case SafetyStatus::Fallback:
      return "fallback";
    case SafetyStatus::Infeasible:
      return "infeasible";
    case SafetyStatus::Failed:
      return "failed";
  }
  return "not_used";
}

ControllerCommand Controller::make_command() const {
  const NavigationModel& m = model();
  ControllerCommand c;
  c.u.assign(m.n, 0.0);
  c.unicycle.assign(m.n_agents, UnicycleCommand{});
  c.k_before.assign(m.k_ranges.size(), 0.0);
  return c;
}

}  // namespace hybridnav::controller
