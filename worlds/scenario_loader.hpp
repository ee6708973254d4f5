#pragma once
// Strict loading of scenario files (YAML schema version 1, docs/scenarios.md). Every mistake is
// reported as "file:line:col: error: key.path: message", all of a file's errors together.

#include "worlds/scenario.hpp"

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hybridnav::worlds {

/// One problem found in a scenario file.
struct ScenarioDiagnostic {
  SourceLocation location;
  std::string key_path;  ///< e.g. "controller.gamma1.min", "robots[2].x_m" (list items count from 1)
  std::string message;
  std::string detail;    ///< extra lines (an expression with a caret), may be empty

  /// "file:line:col: error: key.path: message" plus the detail lines.
  std::string format() const;
};

/// Thrown when a scenario has errors; what() lists them all.
class ScenarioError : public std::runtime_error {
 public:
  explicit ScenarioError(std::vector<ScenarioDiagnostic> diagnostics);
  const std::vector<ScenarioDiagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<ScenarioDiagnostic> diagnostics_;
};

/// A "key.path=value" override applied to the YAML before it is checked (used by sweeps).
struct ScenarioOverride {
  std::string key_path;  ///< dotted path, list items as [i] counting from 1: "robots[2].x_m"
  std::string value;     ///< YAML text of the new value: "0.01", "[1, 2]", "true"
};

/// Parses "key.path=value" (throws std::invalid_argument on a malformed override).
ScenarioOverride parse_override(std::string_view text);

/// Loads and checks a scenario from YAML text; file_name is used in messages only.
Scenario load_scenario_text(std::string_view yaml_text, const std::string& file_name,
                            const std::vector<ScenarioOverride>& overrides = {});

/// Reads and loads a scenario file. Throws ScenarioError (also for an unreadable file).
Scenario load_scenario_file(const std::string& path,
                            const std::vector<ScenarioOverride>& overrides = {});

/// The whole resolved scenario as YAML, every default written out; loads back to the same values.
std::string emit_scenario(const Scenario& scenario);

/// Total number of target polynomials s (patrol polynomials of each robot, then formation).
std::size_t target_polynomial_count(const Scenario& scenario);

}  // namespace hybridnav::worlds
