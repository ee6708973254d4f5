#pragma once
// `hybridnav export robotarium`: a scenario's controller, as `design` resolves it, written as a
// Robotarium submission: one main.py that needs only numpy and the Robotarium's `rps` API. The
// controller's data are the compiled model's monomial tables (controller/compiled_polynomials.hpp),
// its functions numpy transcriptions of controller/navigation_field.cpp, hybrid_jump.cpp and
// command_scaling.cpp that keep their order of operations (docs/robotarium.md, "Export").

#include "engine/controller_setup.hpp"
#include "worlds/scenario.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace hybridnav::engine {

/// A scenario that has no Robotarium export (too many robots, outside the arena, a controller or
/// key without an export, ...): what is wrong and why. Nothing is written.
class ExportRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The Robotarium's limits an export is checked against.
struct RobotariumLimits {
  std::size_t max_robots{20};                  ///< GRITSbots one experiment may use
  double boundaries[4]{-1.6, 1.6, -1.0, 1.0};  ///< x_min, x_max, y_min, y_max (m)
  double robot_radius_m{0.055};                ///< ROBOT_DIAMETER / 2: a pose this close to a boundary is refused
  /// The initialization drive's unicycle barrier keeps the points 0.05 m ahead of the axles
  /// 0.15 + 2 x 0.05 m apart, and stops within 0.05 m of the target: targets closer than this
  /// cannot be reached (m).
  double init_min_separation_m{0.25};
  double init_projection_m{0.05};
};

/// The scenario overrides every export applies (the robots move as the Robotarium steps them):
/// kinematic.model=unicycle, kinematic.integrator=robotarium.
std::vector<std::string> robotarium_export_overrides();

/// What an export writes.
struct RobotariumExport {
  std::string main_py;             ///< DIR/main.py
  std::size_t iterations{0};       ///< the loop's iterations: ceil(duration / 0.033)
  std::vector<std::string> notes;  ///< what the export changed or the user should know
};

/// Writes the submission for a scenario loaded with robotarium_export_overrides() and its built
/// controller. scenario_label names it in the script's header. Throws ExportRefused.
RobotariumExport export_robotarium(const worlds::Scenario& scenario, const ControllerSetup& setup,
                                   const std::string& scenario_label, const RobotariumLimits& limits = {});

/// The file names the script writes each iteration (np.save format, in the working directory).
inline constexpr const char* kExportPosesFile = "hybridnav_poses.npy";
inline constexpr const char* kExportLogFile = "hybridnav_log.npy";

}  // namespace hybridnav::engine
