#pragma once
// What a scenario error is: a located diagnostic ("file:line:col: error: key.path: message") and
// the exception that carries all of a file's diagnostics.

#include "worlds/scenario.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace hybridnav::worlds {

/// One problem found in a scenario file.
struct ScenarioDiagnostic {
  SourceLocation location;
  std::string key_path;  ///< e.g. "controller.gamma1.min", "robots[2].x_m" (list items count from 1)
  std::string message;
  std::string detail;  ///< extra lines (an expression with a caret), may be empty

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

/// An error with a single diagnostic at file:line:column (line 0: the file alone).
ScenarioError single_error(const std::string& file, int line, int column, const std::string& path,
                           const std::string& message);

/// "file:line:col: warning: key.path: message" (the form of Scenario::load_warnings).
std::string format_warning(const SourceLocation& at, const std::string& key_path, const std::string& message);

}  // namespace hybridnav::worlds
