#pragma once
// Strict loading of scenario files (YAML schema version 1, docs/scenarios.md). Every mistake is
// reported as "file:line:col: error: key.path: message", all of a file's errors together.
// The loader's parts: scenario_diagnostics.hpp (errors), strict_yaml_reader.hpp (typed reads),
// scenario_fields.hpp (the field tables), scenario_sections.hpp (the section readers and the
// checks across them), scenario_overrides.hpp (--set) and scenario_emitter.hpp (scenario.yaml).

#include "worlds/scenario.hpp"
#include "worlds/scenario_diagnostics.hpp"
#include "worlds/scenario_emitter.hpp"
#include "worlds/scenario_overrides.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace hybridnav::worlds {

/// Loads and checks a scenario from YAML text; file_name is used in messages only.
Scenario load_scenario_text(std::string_view yaml_text, const std::string& file_name,
                            const std::vector<ScenarioOverride>& overrides = {});

/// Reads and loads a scenario file. Throws ScenarioError (also for an unreadable file).
Scenario load_scenario_file(const std::string& path, const std::vector<ScenarioOverride>& overrides = {});

/// The warning for the settings a kinematic run ignores (noise.*, ground.*, disturbances, written
/// in the file or by --set): one "file:line:col: warning: ..." line at the first of them, or "".
std::string kinematic_mode_warning(const Scenario& scenario);

/// Total number of target polynomials s (patrol polynomials of each robot, then formation).
std::size_t target_polynomial_count(const Scenario& scenario);

}  // namespace hybridnav::worlds
