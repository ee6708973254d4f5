#pragma once
// The kinematic mode: integrates dx/dt = f(x, k) (ideal points) or the unicycles through (26)
// and the uniform scaling, with the jumps of k located on the jump set.

#include "engine/controller_setup.hpp"
#include "engine/run_metrics.hpp"
#include "engine/run_output.hpp"
#include "engine/run.hpp"
#include "engine/time_series_log.hpp"

#include <vector>

namespace hybridnav::engine {

/// Integrates the scenario in kinematic mode, writing trajectory rows to csv (and the same rows'
/// times to series, when given), events and
/// metrics to the given sinks; a sampled run also fills summary's kinematic_integrator,
/// control_ticks and safety fields. Returns the simulated time reached. Throws RunAborted.
double run_kinematic_loop(const worlds::Scenario& scenario, const ControllerSetup& setup, const RunSettings& settings,
                          CsvWriter& trajectory, std::vector<RunEvent>& events, RunMetrics& metrics,
                          RunSummary& summary, TimeSeriesLog* series = nullptr);

/// True when the run is sampled at the control period (kinematic.integrator: sampled, or any
/// controller but the hybrid one), false when the hybrid flow is integrated in continuous time.
bool kinematic_loop_is_sampled(const worlds::Scenario& scenario, const ControllerSetup& setup);

/// The columns of trajectory.csv in kinematic mode.
std::vector<std::string> kinematic_trajectory_columns();

}  // namespace hybridnav::engine
