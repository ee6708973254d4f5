#pragma once
// Running a scenario headless and writing its run directory (docs/outputs.md):
// summary.json, trajectory.csv, events.csv and scenario.yaml.

#include "engine/controller_setup.hpp"
#include "engine/run_metrics.hpp"
#include "engine/run_output.hpp"
#include "engine/run_record.hpp"
#include "engine/run_settings.hpp"
#include "engine/run_summary.hpp"
#include "worlds/scenario.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace hybridnav::engine {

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

}  // namespace hybridnav::engine
