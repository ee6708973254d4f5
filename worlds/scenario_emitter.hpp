#pragma once
// The emitter of scenario.yaml: the whole resolved scenario as YAML, every default written out.

#include "worlds/scenario.hpp"

#include <string>

namespace hybridnav::worlds {

/// The whole resolved scenario as YAML, every default written out; loads back to the same values.
std::string emit_scenario(const Scenario& scenario);

}  // namespace hybridnav::worlds
