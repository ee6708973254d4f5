#pragma once
// What every loop records of a controller's commands, identically for every controller: jumps of
// k, the first stall, entering a barrier in the measured state, and the safety filter's failures.

#include "controller/controller.hpp"
#include "engine/run_metrics.hpp"
#include "engine/run_output.hpp"
#include "engine/run_summary.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace hybridnav::engine {

/// Tracks one run's controller events; record() once per tick after the controller step.
class ControllerEvents {
 public:
  explicit ControllerEvents(const controller::Controller& controller) : controller_(controller) {}

  /// Records the command of the tick at t (s) made from state (after the step).
  void record(double t_s, const controller::ControllerCommand& command, const controller::ControllerState& state,
              RunMetrics& metrics, std::vector<RunEvent>& events);

  /// Sets summary.safety (safety_infeasible_ticks, ..., active_constraints_mean) for the baselines;
  /// leaves it unset for the hybrid controller, which has no safety filter.
  void write_summary(RunSummary& summary) const;

 private:
  const controller::Controller& controller_;
  bool stall_reported_{false};
  bool xi_hint_reported_{false};
  bool measured_collision_{false};
  controller::SafetyStatus last_safety_{controller::SafetyStatus::Solved};
  std::uint64_t infeasible_{0}, failed_{0}, fallback_{0}, ticks_{0}, active_sum_{0};
};

/// The hybrid controller's "stall" detail: how slow, V, the scales of the field's two terms, and
/// what to change, naming only settings the model does not already have.
std::string hybrid_stall_message(const controller::NavigationModel& model, const controller::FieldEvaluation& eval,
                                 std::span<const double> k, double max_speed_mps);

/// The "hint" event after the first empty Xi: what to change, naming only settings not already set.
std::string xi_empty_hint(const controller::NavigationModel& model);

/// What makes the field singular or too stiff at x (for a failed integration step): the fastest
/// robot's speed |f_i| (m/s), the term that dominates it (convergence and patrol, gamma1 b^2, or
/// collision, gamma2 / b), log b and the smallest barrier factor by name. workspace: scratch.
std::string singular_field_text(const controller::NavigationModel& model, std::span<const double> x,
                                std::span<const double> k, controller::FieldWorkspace& workspace);

/// The detail of a "stall" event for this controller.
std::string stall_message(const controller::Controller& controller, const controller::ControllerCommand& command);

}  // namespace hybridnav::engine
