#include "engine/controller_events.hpp"

#include "common/number_text.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace hybridnav::engine {

std::string hybrid_stall_message(const controller::NavigationModel& m, const controller::FieldEvaluation& e,
                                 std::span<const double> k, double max_speed_mps) {
  using controller::BarrierKind;
  std::string text = "the robots have stopped (fastest " + common::run_file_number(max_speed_mps) +
                     " m/s) with V = " + common::run_file_number(e.V) + ": gamma1 b^2 = e^" +
                     common::run_file_number(e.log_gamma1_b2) + " and gamma2 / b = e^" +
                     common::run_file_number(e.log_barrier_scale) + " freeze the field (b = e^" +
                     common::run_file_number(e.log_b) + ")";
  bool patrol = false;
  for (std::size_t c = 2; c < k.size(); ++c) patrol = patrol || k[c] != 0.0;
  std::vector<std::string> tries;
  if (patrol && m.hybrid.chi_scaling == controller::ChiScaling::Constant && !m.auto_tuned) {
    tries.push_back("controller.chi_mode: unit_speed (robots queued on one curve stop like this with a constant chi)");
  }
  if (m.barrier == BarrierKind::Product && m.factor_count() > 10) {
    tries.push_back("controller.barrier: local (only factors near contact count, so b stays near 1)");
  }
  if (!m.auto_tuned) tries.push_back("controller.tuning: auto (gamma1's box from the scales of b and f_b)");
  if (e.log_gamma1_b2 < std::log(m.k_ranges[0].max) + 2.0 * e.log_b - 1e-9 || tries.empty()) {
    tries.push_back("a larger controller.gamma1 max than " + common::run_file_number(m.k_ranges[0].max) +
                    " (gamma1 b^2 is what moves the robots)");
  }
  text += "; try ";
  for (std::size_t i = 0; i < tries.size(); ++i) text += (i ? ", or " : "") + tries[i];
  return text;
}

std::string xi_empty_hint(const controller::NavigationModel& m) {
  std::vector<std::string> tries;
  if (m.barrier == controller::BarrierKind::Product && m.factor_count() > 10) {
    tries.push_back("controller.barrier: local (b no longer spans decades, so gamma1 b^2 can reach rho)");
  }
  if (!m.auto_tuned)
    tries.push_back("controller.tuning: auto (b_min and the gamma boxes from b at the start and on V)");
  tries.push_back("a smaller controller.b_min than " + common::exp_text(m.log_b_min) +
                  " (rho = 1/2 gamma1_min b_min p'Lambda p must stay below what gamma1_max b^2 can give)");
  tries.push_back("a wider gamma1 box (max above " + common::run_file_number(m.k_ranges[0].max) + ", min below " +
                  common::run_file_number(m.k_ranges[0].min) + ")");
  std::string text = "Xi is empty: no k in A reaches l <= -rho here; try ";
  for (std::size_t i = 0; i < tries.size(); ++i) text += (i ? ", or " : "") + tries[i];
  return text;
}

std::string singular_field_text(const controller::NavigationModel& m, std::span<const double> x,
                                std::span<const double> k, controller::FieldWorkspace& ws) {
  const controller::FieldEvaluation e = controller::evaluate_field(m, x, k, ws);
  std::vector<double> f(2 * m.n_agents);
  controller::field_velocity(e, ws, f);
  std::size_t fastest = 0;
  double speed = -1.0;
  bool finite = true;
  for (std::size_t i = 0; i < m.n_agents; ++i) {
    const double v = std::hypot(f[2 * i], f[2 * i + 1]);
    finite = finite && std::isfinite(v);
    if (v > speed || !std::isfinite(v)) {
      speed = v;
      fastest = i;
    }
  }
  std::string text =
      finite ? "robot " + std::to_string(fastest + 1) + " would move at " + common::run_file_number(speed) + " m/s"
             : "the field is not finite at robot " + std::to_string(fastest + 1);
  const bool barrier_dominates = e.log_barrier_scale > e.log_gamma1_b2;
  text +=
      std::string(": the ") +
      (barrier_dominates ? "collision term (gamma2 / b = e^" + common::run_file_number(e.log_barrier_scale)
                         : "convergence and patrol term (gamma1 b^2 = e^" + common::run_file_number(e.log_gamma1_b2)) +
      ") dominates, b = e^" + common::run_file_number(e.log_b);
  if (m.factor_count() > 0 && std::isfinite(e.min_factor)) {
    text += ", the smallest barrier factor is " + m.factor_name(e.min_factor_index) + " (" +
            common::run_file_number(e.min_factor) + ")";
  }
  return text;
}

std::string stall_message(const controller::Controller& c, const controller::ControllerCommand& cmd) {
  if (c.type() == controller::ControllerType::Hybrid) {
    return hybrid_stall_message(c.model(), cmd.field, std::span<const double>(), cmd.max_speed_mps);
  }
  return "the robots have stopped (fastest " + common::run_file_number(cmd.max_speed_mps) +
         " m/s) with V = " + common::run_file_number(cmd.field.V) + ": the " +
         std::string(controller::to_string(c.type())) +
         " safety filter cancels the nominal task (a deadlock between robots or against an obstacle)";
}

void ControllerEvents::record(double t, const controller::ControllerCommand& cmd,
                              const controller::ControllerState& state, RunMetrics& metrics,
                              std::vector<RunEvent>& events) {
  using controller::SafetyStatus;
  if (cmd.jumped) metrics.record_jump(JumpRecord{t, cmd.k_before, state.k, cmd.xi_empty}, events);
  if (cmd.jumped && cmd.xi_empty && !xi_hint_reported_ && controller_.type() == controller::ControllerType::Hybrid) {
    xi_hint_reported_ = true;
    events.push_back({t, "hint", xi_empty_hint(controller_.model())});
  }
  if (cmd.stalled && !stall_reported_) {
    stall_reported_ = true;
    events.push_back({t, "stall",
                      controller_.type() == controller::ControllerType::Hybrid
                          ? hybrid_stall_message(controller_.model(), cmd.field, state.k, cmd.max_speed_mps)
                          : stall_message(controller_, cmd)});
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
        events.push_back(
            {t, "safety_infeasible",
             "the " + name + " QP has no solution: its last iterate, scaled into the speed limit, is used"});
        break;
      case SafetyStatus::Failed:
        events.push_back({t, "safety_failed",
                          "the " + name + " solver failed (iteration limit or inaccurate): its finite output is used"});
        break;
      case SafetyStatus::Fallback:
        events.push_back(
            {t, "orca_fallback",
             std::to_string(cmd.fallback_robots) + " robots' ORCA LP is infeasible: the 3-D fallback LP decides them"});
        break;
      default:
        break;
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
