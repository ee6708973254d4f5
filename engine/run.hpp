#pragma once
// Running a scenario headless and writing its run directory (docs/outputs.md):
// summary.json, trajectory.csv, events.csv and scenario.yaml.

#include "engine/controller_setup.hpp"
#include "engine/run_metrics.hpp"
#include "engine/run_output.hpp"
#include "engine/run_summary.hpp"
#include "worlds/scenario.hpp"

#include <atomic>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace hybridnav::engine {

/// How to run.
struct RunSettings {
  std::filesystem::path out_dir;      ///< empty: no run folder, nothing is written

  bool force{false};                  ///< allow a non-empty out_dir (previous outputs are replaced)
  std::string scenario_path;          ///< recorded in summary.json
  bool progress{false};               ///< a progress line on stderr
  double wall_time_limit_s{0.0};      ///< 0: none; otherwise the run fails when it takes longer
  const std::atomic<bool>* cancel{nullptr};  ///< set to stop the run (it then fails)
  NumericTable* trajectory{nullptr};  ///< receives trajectory.csv's rows too (nullptr: not kept)
  NumericTable* timeseries{nullptr};  ///< receives timeseries.csv's rows too (text columns as NaN; nullptr: not kept)
  RunSeries* series{nullptr};         ///< receives V and the least pair distance at every observation
};

/// What a run produced. summary is also written to out_dir/summary.json (to_json).
struct RunResult {
  bool ok{false};
  std::string error;  ///< why it failed (also in summary.json)
  RunSummary summary;
  std::vector<RunEvent> events;  ///< events.csv's rows, sorted by time
};

/// Runs a scenario whose controller is already built. Never throws for failures inside the run:
/// they end in a summary with "status": "failed" (outputs written so far are kept). Throws
/// RunFolderRefused when out_dir cannot take a run and common::OutputError when a file cannot be
/// written (out_dir is then incomplete: write into a StagedRunFolder to keep --out whole).
RunResult run_scenario(const worlds::Scenario& scenario, const ControllerSetup& setup, RunMode mode,
                       const RunSettings& settings);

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

/// Raised inside a loop to stop it (time limit, cancel, non-finite state).
class RunAborted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace hybridnav::engine
