#include "worlds/scenario_diagnostics.hpp"

namespace hybridnav::worlds {

std::string ScenarioDiagnostic::format() const {
  std::string out = location.file.empty() ? std::string("<scenario>") : location.file;
  if (location.line > 0) {
    out += ":" + std::to_string(location.line) + ":" + std::to_string(location.column);
  }
  out += ": error: ";
  if (!key_path.empty()) out += key_path + ": ";
  out += message;
  if (!detail.empty()) out += "\n" + detail;
  return out;
}

namespace {
std::string join_diagnostics(const std::vector<ScenarioDiagnostic>& diags) {
  std::string out;
  for (std::size_t i = 0; i < diags.size(); ++i) {
    if (i) out += "\n";
    out += diags[i].format();
  }
  return out;
}
}  // namespace

ScenarioError::ScenarioError(std::vector<ScenarioDiagnostic> diagnostics)
    : std::runtime_error(join_diagnostics(diagnostics)), diagnostics_(std::move(diagnostics)) {}

// One error as an exception (built step by step: GCC 12 warns falsely on the braced form).
ScenarioError single_error(const std::string& file, int line, int column, const std::string& path,
                           const std::string& message) {
  std::vector<ScenarioDiagnostic> diags(1);
  diags[0].location.file = file;
  diags[0].location.line = line;
  diags[0].location.column = column;
  diags[0].key_path = path;
  diags[0].message = message;
  return ScenarioError(std::move(diags));
}

std::string format_warning(const SourceLocation& at, const std::string& key_path, const std::string& message) {
  std::string out = at.file.empty() ? std::string("<scenario>") : at.file;
  if (at.line > 0) out += ":" + std::to_string(at.line) + ":" + std::to_string(at.column);
  out += ": warning: ";
  if (!key_path.empty()) out += key_path + ": ";
  return out + message;
}

}  // namespace hybridnav::worlds
