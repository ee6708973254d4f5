#pragma once
// What a run that failed, stalled or ended unconverged should tell its user on the terminal: the
// most useful line of its events (the same text as events.csv) and the one command to try next.

#include "engine/controller_setup.hpp"
#include "engine/run.hpp"
#include "worlds/scenario.hpp"

#include <optional>
#include <string>

namespace hybridnav::engine {

/// A hint for the terminal: the text (an event's detail, or why the run is not converged) and the
/// command to try next (a full `hybridnav ...` line).
struct RunHint {
  std::string text;
  std::string command;
};

/// The hint of a run, or nullopt when it completed and converged. scenario_path and mode_name are
/// the ones the user ran (they go into the command).
std::optional<RunHint> next_step_hint(const worlds::Scenario& scenario, const ControllerSetup& setup,
                                      const RunResult& result, const std::string& scenario_path,
                                      const std::string& mode_name);

}  // namespace hybridnav::engine
