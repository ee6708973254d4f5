#pragma once
// The section readers of a scenario file (arena, robots, patrol, formation, obstacles,
// controller, timing, kinematic, noise, disturbances, ground, snapshots, metrics) on the strict
// YAML reader, and the checks across sections made once everything is read.

#include "worlds/scenario.hpp"
#include "worlds/strict_yaml_reader.hpp"

namespace hybridnav::worlds {

/// Reads every section of root (a map whose top-level keys are already checked) into s.
void read_scenario_sections(StrictYamlReader& r, const YAML::Node& root, Scenario& s);

/// Refuses runs whose integration or physics steps would exceed 1e8 steps.
/// Refuses controller settings that do not fit together: `unicycle_map: si_to_uni` maps a velocity
/// of the axle midpoint, so it is refused where the safety filter acts on P (the `hybridnav`
/// barrier pipeline, ORCA). (The robotarium pipelines map by si_to_uni at the axle midpoint
/// whatever unicycle_map says.)
void check_controller_combinations(StrictYamlReader& r, const Scenario& s);

void check_step_counts(StrictYamlReader& r, const Scenario& s);

/// The physical checks the physics world makes (bodies, ground patches, robot placement), each
/// error at the key it comes from. Run on a scenario that read without errors.
void check_physical_setup(StrictYamlReader& r, const Scenario& s);

}  // namespace hybridnav::worlds
