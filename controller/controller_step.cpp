#include "controller/controller_step.hpp"

#include <algorithm>
#include <cmath>

namespace hybridnav::controller {

ControllerState initial_controller_state(const NavigationModel& model) {
  ControllerState s;
  s.k = model.initial_k();
  return s;
}

ControllerCommand make_command(const NavigationModel& model) {
  ControllerCommand c;
  c.u.assign(model.n, 0.0);
  c.unicycle.assign(model.n_agents, UnicycleCommand{});
  c.k_before.assign(model.k_ranges.size(), 0.0);
  return c;
}

bool is_stalled(const NavigationModel& model, const FieldEvaluation& eval, std::span<const double> k,
                double max_speed_mps) {
  if (max_speed_mps >= kStallSpeed_mps) return false;
  bool patrol = false;
  for (std::size_t c = 2; c < k.size() && model.h > 0; ++c) patrol = patrol || k[c] != 0.0;
  return eval.V > 1e-6 || patrol;
}

bool starts_in_jump_set(const NavigationModel& model, std::span<const double> x0, ControllerWorkspace& ws) {
  const std::vector<double> k = model.initial_k();
  const FieldEvaluation e = evaluate_field(model, x0, k, ws.field);
  return in_jump_set(model, e, k);
}

void controller_step(const NavigationModel& model, const CommandScaling& scaling, const ControllerState& state,
                     const ControllerObservation& obs, ControllerState& next, ControllerCommand& cmd,
                     ControllerWorkspace& ws) {
  if (&next != &state) {
    next.k.assign(state.k.begin(), state.k.end());
    next.last_jump_time_s = state.last_jump_time_s;
    next.jump_count = state.jump_count;
  }
  cmd.jumped = false;
  cmd.xi_empty = false;
  cmd.field = evaluate_field(model, obs.positions, next.k, ws.field);
  const bool dwell_over = obs.time_s - next.last_jump_time_s >= model.hybrid.dwell_time_s;
  if (dwell_over && in_jump_set(model, cmd.field, next.k)) {
    std::copy(next.k.begin(), next.k.end(), cmd.k_before.begin());
    cmd.xi_empty = jump_map(model, cmd.field, cmd.k_before, next.k);
    cmd.jumped = true;
    next.last_jump_time_s = obs.time_s;
    ++next.jump_count;
    cmd.field = evaluate_field(model, obs.positions, next.k, ws.field);
  }

  scale_to_unicycle(model, scaling, cmd.field, ws.field.f_hat, obs.headings, cmd);
  cmd.stalled = is_stalled(model, cmd.field, next.k, cmd.max_speed_mps);
}

}  // namespace hybridnav::controller
