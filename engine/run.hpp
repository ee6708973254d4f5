#pragma once
// Running a scenario headless and writing its run directory (docs/outputs.md):
// summary.json, trajectory.csv, events.csv and scenario.yaml.

#include "engine/controller_setup.hpp"
#include "engine/run_summary.hpp"
#include "worlds/scenario.hpp"

#include <atomic>
#include <filesystem>
#include <string>

namespace hybridnav::engine {

/// How to run.
struct RunSettings {
  std::filesystem::path out_dir;
  bool force{false};                  ///< allow a non-empty out_dir (previous outputs are replaced)
  std::string scenario_path;          ///< recorded in summary.json
  bool progress{false};               ///< a progress line on stderr
  double wall_time_limit_s{0.0};      ///< 0: none; otherwise the run fails when it takes longer
  const std::atomic<bool>* cancel{nullptr};  ///< set to stop the run (it then fails)
};

/// What a run produced. summary is also written to out_dir/summary.json (to_json).
struct RunResult {
  bool ok{false};
  std::string error;  ///< why it failed (also in summary.json)
  RunSummary summary;
};

/// Runs a scenario whose controller is already built. Never throws for failures inside the run:
/// they end in a summary with "status": "failed" (outputs written so far are kept). Throws
/// std::runtime_error only when out_dir cannot be prepared.
RunResult run_scenario(const worlds::Scenario& scenario, const ControllerSetup& setup, RunMode mode,
                       const RunSettings& settings);

/// Raised inside a loop to stop it (time limit, cancel, non-finite state).
class RunAborted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace hybridnav::engine
