#pragma once
// `hybridnav import robotarium`: the poses a Robotarium run returned (the real robots, or rps)
// turned into a run folder, as `hybridnav run --mode kinematic` writes one: trajectory.csv of the
// measured poses, timeseries.csv with V, log b, k, the jump margin and the distances recomputed on
// them (the controller replayed tick by tick on the measured poses, as the exported script ran
// it), events.csv and summary.json with the run metrics' code (engine/run_metrics.hpp).

#include "engine/controller_setup.hpp"
#include "engine/run.hpp"
#include "worlds/scenario.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace hybridnav::engine {

/// Poses every TIME_STEP (0.033 s): samples x 3 x N, row 0 x, row 1 y of the axle midpoint (m),
/// row 2 theta (rad), as rps's get_poses() (hybridnav_poses.npy of an exported script).
struct RobotariumPoses {
  std::size_t samples{0};
  std::size_t robots{0};
  std::vector<double> values;  ///< [sample][row][robot], C order
  double at(std::size_t sample, std::size_t row, std::size_t robot) const {
    return values[(sample * 3 + row) * robots + robot];
  }
};

/// Reads a .npy file (np.save: float64, either byte order, C or Fortran order) of shape
/// (T, 3, N), or (3, N) for one sample. Throws std::runtime_error naming the file and what is wrong.
RobotariumPoses read_robotarium_poses(const std::filesystem::path& npy);

/// Writes the run folder of poses into settings.out_dir (a StagedRunFolder's staging: the caller
/// commits it): scenario.yaml, trajectory.csv, timeseries.csv, events.csv, summary.json. The
/// scenario must be the exported one (loaded with robotarium_export_overrides()). Samples from
/// the first one with a NaN on are dropped (a run cut short) with a warning event. source names
/// the data in the events. Throws std::runtime_error when the poses do not fit the scenario.
RunResult import_robotarium(const worlds::Scenario& scenario, const ControllerSetup& setup,
                            const RobotariumPoses& poses, const RunSettings& settings, const std::string& source);

}  // namespace hybridnav::engine
