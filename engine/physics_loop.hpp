#pragma once
// The physics mode: the fixed-rate loop of sense, control, actuate and step. Each control tick
// (period T, zero-order hold):
//   1. sense: the true pose of each robot's point P from Bullet, plus seeded Gaussian noise on
//      position and heading, delayed by noise.delay_ticks ticks;
//   2. control: the hybrid controller step (jump if in D, f(x, k), (26), uniform scaling);
//   3. actuate: wheel speeds from (v, w), saturation per wheel, optional wheel noise
//      a = f (w + b), the motors;
//   4. step: physics_substeps Bullet steps of dt = T / substeps;
//   then log and measure (metrics from the true poses).

#include "engine/controller_setup.hpp"
#include "engine/physics_world.hpp"
#include "engine/run.hpp"
#include "engine/run_metrics.hpp"
#include "engine/run_output.hpp"

#include <nlohmann/json.hpp>

#include <vector>

namespace hybridnav::engine {

/// The Bullet world of a scenario: walls, obstacle bodies, ground, robots with their axle at
/// P - L (cos theta, sin theta), dt = control period / substeps.
PhysicsWorldConfig physics_config(const worlds::Scenario& scenario);

/// Runs the physics loop, writing trajectory rows, events and metrics; physics-only summary
/// fields go into extra. Returns the simulated time reached. Throws RunAborted or
/// std::invalid_argument (a world that cannot be built).
double run_physics_loop(const worlds::Scenario& scenario, const ControllerSetup& setup, const RunSettings& settings,
                        CsvWriter& trajectory, std::vector<RunEvent>& events, RunMetrics& metrics,
                        nlohmann::json& extra);

/// The columns of trajectory.csv in physics mode: the kinematic ones, then the axle pose, the
/// measured pose, the commanded (v, w) and the commanded and actual wheel speeds.
std::vector<std::string> physics_trajectory_columns();

}  // namespace hybridnav::engine
