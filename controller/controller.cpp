#include "controller/controller.hpp"

namespace hybridnav::controller {

std::string_view to_string(ControllerType type) {
  switch (type) {
    case ControllerType::Hybrid: return "hybrid";
    case ControllerType::BarrierCertificate: return "barrier_certificate";
    case ControllerType::Orca: return "orca";
  }
  return "hybrid";
}

std::string_view to_string(SafetyStatus status) {
  switch (status) {
    case SafetyStatus::NotUsed: return "not_used";
    case SafetyStatus::Solved: return "solved";
    case SafetyStatus::Fallback: return "fallback";
    case SafetyStatus::Infeasible: return "infeasible";
    case SafetyStatus::Failed: return "failed";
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
