#include "engine/run_record.hpp"

#include "common/file_output.hpp"
#include "engine/run_folder.hpp"
#include "worlds/scenario_emitter.hpp"

#include <algorithm>

namespace hybridnav::engine {

void begin_run_folder(const std::filesystem::path& out_dir, bool force, const worlds::Scenario& s) {
  if (out_dir.empty()) return;
  prepare_run_directory(out_dir, force);
  common::write_file_atomically(out_dir / "scenario.yaml", worlds::emit_scenario(s));
}

std::vector<RunEvent> initial_run_events(const worlds::Scenario& s, const ControllerSetup& setup) {
  std::vector<RunEvent> events;
  events.push_back({0.0, "controller", std::string(controller::to_string(setup.controller->type()))});
  for (const auto& w : s.load_warnings) events.push_back({0.0, "warning", w});
  for (const auto& w : setup.feasibility.warnings) events.push_back({0.0, "warning", w});
  return events;
}

void finish_run_events(std::vector<RunEvent>& events, const worlds::Scenario& s, const RunMetrics& metrics,
                       const std::string& error, double sim_time_s) {
  if (!error.empty()) events.push_back({sim_time_s, "failed", error});
  if (error.empty() && metrics.converged()) {
    events.push_back({metrics.time_to_converge_s(), "converged",
                      "every robot stays within " + common::run_file_number(s.timing.convergence_tolerance_m) +
                          " m of its target set from here on (V " + common::run_file_number(metrics.last_V()) +
                          " at the end)"});
  }
  std::stable_sort(events.begin(), events.end(), [](const RunEvent& a, const RunEvent& b) { return a.t_s < b.t_s; });
}

void finish_run_summary(RunSummary& summary, const worlds::Scenario& s, const ControllerSetup& setup, RunMode mode,
                        const RunMetrics& metrics, const std::string& error, double sim_time, double wall,
                        const std::string& scenario_path) {
  const bool ok = error.empty();
  summary.scenario = s.name;
  summary.scenario_file = scenario_path;
  summary.mode = mode;
  summary.seed = s.seed;
  summary.status = ok ? RunStatus::Ok : RunStatus::Failed;
  if (!ok) summary.error = error;
  summary.robots = s.robots.size();
  summary.sim_time_s = sim_time;
  summary.wall_time_s = wall;
  summary.real_time_factor = wall > 0 ? sim_time / wall : 0.0;
  metrics.write_summary(summary, sim_time, ok);
  summary.controller = setup.controller->type();
  summary.starts_in_jump_set = setup.starts_in_jump_set;
  summary.warnings = setup.feasibility.warnings;
}

}  // namespace hybridnav::engine
