#include "engine/controller_events.hpp"

#include <string>

namespace hybridnav::engine {

std::string stall_message(const controller::Controller& c, const controller::ControllerCommand& cmd) {
  if (c.type() == controller::ControllerType::Hybrid) return stall_message(cmd.field, cmd.max_speed_mps);
  return "the robots have stopped (fastest " + format_number(cmd.max_speed_mps) + " m/s) with V = " +
         format_number(cmd.field.V) + ": the " + std::string(controller::to_string(c.type())) +
         " safety filter cancels the nominal task (a deadlock between robots or against an obstacle)";
}

void ControllerEvents::record(double t, const controller::ControllerCommand& cmd, const controller::ControllerState& state,
                              RunMetrics& metrics, std::vector<RunEvent>& events) {
  using controller::SafetyStatus;
  if (cmd.jumped) metrics.record_jump(JumpRecord{t, cmd.k_before, state.k, cmd.xi_empty}, events);
  if (cmd.stalled && !stall_reported_) {
    stall_reported_ = true;
    events.push_back({t, "stall", stall_message(controller_, cmd)});
  }
  if (cmd.field.collision != measured_collision_) {
    measured_collision_ = cmd.field.collision;
    if (measured_collision_) {
      events.push_back({t, "measured_collision",
                        "the measured state is inside a barrier (" +
                            controller_.model().factor_name(cmd.field.collision_factor) +
                            "); the controller pushes out of it"});
    }
  }
  if (cmd.safety == SafetyStatus::NotUsed) return;
  ++ticks_;
  active_sum_ += cmd.active_constraints;
  infeasible_ += cmd.safety == SafetyStatus::Infeasible ? 1 : 0;
  failed_ += cmd.safety == SafetyStatus::Failed ? 1 : 0;
  fallback_ += cmd.safety == SafetyStatus::Fallback ? 1 : 0;
  if (cmd.safety != last_safety_ && cmd.safety != SafetyStatus::Solved) {
    const std::string name(controller::to_string(controller_.type()));
    switch (cmd.safety) {
      case SafetyStatus::Infeasible:
        events.push_back({t, "safety_infeasible", "the " + name + " QP has no solution: its last iterate, scaled into the speed limit, is used"});
        break;
      case SafetyStatus::Failed:
        events.push_back({t, "safety_failed", "the " + name + " solver failed (iteration limit or inaccurate): its finite output is used"});
        break;
      case SafetyStatus::Fallback:
        events.push_back({t, "orca_fallback", std::to_string(cmd.fallback_robots) +
                                                  " robots' ORCA LP is infeasible: the 3-D fallback LP decides them"});
        break;
      default: break;
    }
  }
  last_safety_ = cmd.safety;
}

void ControllerEvents::write_summary(RunSummary& summary) const {
  if (controller_.type() == controller::ControllerType::Hybrid) return;
  SafetySummary& f = summary.safety.emplace();
  f.safety_infeasible_ticks = infeasible_;
  f.safety_failed_ticks = failed_;
  f.safety_fallback_ticks = fallback_;
  f.active_constraints_mean = ticks_ ? static_cast<double>(active_sum_) / static_cast<double>(ticks_) : 0.0;
}

}  // namespace hybridnav::engine
