#pragma once
// The events and summary fields every run has, whatever drives it (run_scenario, a stepped
// RunSession): the first events, the closing ones and the common summary fields.

#include "engine/controller_setup.hpp"
#include "engine/run_metrics.hpp"
#include "engine/run_output.hpp"
#include "engine/run_summary.hpp"
#include "worlds/scenario.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace hybridnav::engine {

/// Opens a run's folder (when out_dir is not empty): prepares it (force: replace a run there) and
/// writes scenario.yaml, the scenario as resolved.
void begin_run_folder(const std::filesystem::path& out_dir, bool force, const worlds::Scenario& scenario);

/// The events a run starts with: its controller, the scenario's and the feasibility warnings.
std::vector<RunEvent> initial_run_events(const worlds::Scenario& scenario, const ControllerSetup& setup);

/// The end of a run's events: "failed" (when error is not empty) or "converged", then sorted by time.
void finish_run_events(std::vector<RunEvent>& events, const worlds::Scenario& scenario, const RunMetrics& metrics,
                       const std::string& error, double sim_time_s);

/// The summary fields every run has (identity, status, times, metrics, controller), as written to
/// summary.json; the loop's own fields (physics, safety, control_ticks) are filled before.
void finish_run_summary(RunSummary& summary, const worlds::Scenario& scenario, const ControllerSetup& setup,
                        RunMode mode, const RunMetrics& metrics, const std::string& error, double sim_time_s,
                        double wall_time_s, const std::string& scenario_path);

}  // namespace hybridnav::engine
