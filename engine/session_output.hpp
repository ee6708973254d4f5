#pragma once
// A run folder from a RunSession stepped by someone else (Python's Simulation, the
// Robotarium facade): the same files `hybridnav run` writes, for the ticks stepped so far.

#include "engine/simulation.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace hybridnav::engine {

/// Writes session's run so far into dir (scenario.yaml, trajectory.csv, timeseries.csv, events.csv, summary.json)
/// through a StagedRunFolder, as `hybridnav run --out dir` does; scenario_file goes into the
/// summary. Refuses a non-empty dir unless force. Returns the files of a previous run it replaced.
/// Throws RunFolderRefused, common::FolderBusy or common::OutputError.
std::vector<std::string> write_session_run(const RunSession& session, const std::filesystem::path& dir, bool force,
                                           const std::string& scenario_file = "");

}  // namespace hybridnav::engine
