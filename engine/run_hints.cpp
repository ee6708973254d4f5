#include "engine/run_hints.hpp"

#include "engine/run_output.hpp"

#include "common/number_text.hpp"

#include <cmath>

namespace hybridnav::engine {

namespace {

const RunEvent* first_event(const RunResult& r, const std::string& kind) {
  for (const auto& e : r.events) {
    if (e.kind == kind) return &e;
  }
  return nullptr;
}

std::string quoted(const std::string& path) {
  return path.find_first_of(" '\"$") == std::string::npos ? path : "'" + path + "'";
}

// The one setting to try first, in the order the events' hints list them: a --set argument, or
// empty when none of them applies (then `hybridnav design --suggest`).
std::string first_setting(const worlds::Scenario& s, const ControllerSetup& setup, bool stalled) {
  if (s.controller.type != controller::ControllerType::Hybrid || !setup.model) return "";
  const controller::NavigationModel& m = *setup.model;
  if (stalled && !m.auto_tuned && m.hybrid.chi_scaling == controller::ChiScaling::Constant && !s.patrol.empty()) {
    return "controller.chi_mode=unit_speed";
  }
  if (m.barrier == controller::BarrierKind::Product && m.factor_count() > 10) return "controller.barrier=local";
  if (!m.auto_tuned) return "controller.tuning=auto";
  return "";
}

}  // namespace

std::optional<RunHint> next_step_hint(const worlds::Scenario& s, const ControllerSetup& setup, const RunResult& r,
                                      const std::string& scenario_path, const std::string& mode_name) {
  const RunSummary& j = r.summary;
  if (r.ok && j.converged) return std::nullopt;
  const bool has_targets = j.final_target_distance_m.has_value();
  if (r.ok && !has_targets) return std::nullopt;  // nothing to converge to (controller.type external)
  const std::string run = "hybridnav run " + quoted(scenario_path) + " --mode " + mode_name;
  const RunEvent* hint = first_event(r, "hint");
  const RunEvent* stall = first_event(r, "stall");
  RunHint h;
  if (hint) {
    h.text = hint->detail + " (at t = " + common::run_file_number(hint->t_s) + " s)";
  } else if (stall) {
    h.text = stall->detail + " (at t = " + common::run_file_number(stall->t_s) + " s)";
  } else if (!r.ok) {
    h.text = r.error;
  } else {
    h.text = "the run ended with a robot " + common::distance_text(*j.final_target_distance_m) +
             " from its target set (timing.convergence_tolerance_m is " +
             common::distance_text(j.convergence_tolerance_m.value_or(s.timing.convergence_tolerance_m)) + ")";
  }
  const bool continuous_point = mode_name == "kinematic" &&
                                s.kinematic.model == worlds::KinematicSettings::Model::Point &&
                                (s.kinematic.integrator == worlds::KinematicSettings::Integrator::Adaptive ||
                                 s.kinematic.integrator == worlds::KinematicSettings::Integrator::FixedStep);
  // A run that ran cleanly and only ended short of the tolerance gets the longer run first; the
  // settings are for runs the controller had trouble with.
  const bool ended_short = r.ok && !hint && !stall;
  const std::string setting = ended_short ? "" : first_setting(s, setup, stall != nullptr);
  if (!setting.empty()) {
    h.command = run + " --set " + setting;
  } else if (!r.ok && continuous_point && r.error.find("step size underflow") != std::string::npos) {
    h.command = run + " --set kinematic.integrator=sampled";
  } else if (ended_short) {
    h.command = run + " --set timing.duration_s=" + common::run_file_number(2 * s.timing.duration_s);
  } else {
    h.command = "hybridnav design " + quoted(scenario_path) + " --suggest";
  }
  return h;
}

}  // namespace hybridnav::engine
