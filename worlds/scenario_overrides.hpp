#pragma once
// `--set key.path=value` overrides: parsed from the command line and applied to a scenario's
// YAML tree before it is checked (so an override gets the same strictness as the file).

#include <string>
#include <string_view>

namespace YAML {
class Node;
}

namespace hybridnav::worlds {

/// A "key.path=value" override applied to the YAML before it is checked (used by sweeps).
struct ScenarioOverride {
  std::string key_path;  ///< dotted path, list items as [i] counting from 1: "robots[2].x_m"
  std::string value;     ///< YAML text of the new value: "0.01", "[1, 2]", "true"
};

/// Parses "key.path=value" (throws std::invalid_argument on a malformed override).
ScenarioOverride parse_override(std::string_view text);

/// Applies one override to the YAML tree, creating maps on the way (throws
/// std::invalid_argument naming the override when it cannot be applied).
void apply_override(YAML::Node root, const ScenarioOverride& o);

/// The place an override's value is reported at: "--set 'key.path=value'".
std::string override_file(const ScenarioOverride& o);

}  // namespace hybridnav::worlds
