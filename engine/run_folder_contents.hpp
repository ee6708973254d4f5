#pragma once
// A run folder (written by `hybridnav run`) read back into memory for pictures: the resolved
// scenario and the sampled poses of every robot, with linear interpolation between samples.

#include "worlds/scenario.hpp"

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace hybridnav::engine {

/// A run folder that cannot be read: no logs, a malformed trajectory row, a robot or time that the
/// run does not have (the user's input: exit code 2).
class RunFolderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The pose of one robot at one time (world frame, m, rad).
struct RobotSample {
  double x_m{0.0};  ///< controlled point P
  double y_m{0.0};
  double theta_rad{0.0};  ///< heading
  double axle_x_m{0.0};   ///< wheel-axle centre: the axle columns when logged, else P - L (cos, sin)
  double axle_y_m{0.0};
};

/// A run folder in memory.
struct RunFolderContents {
  std::filesystem::path dir;
  worlds::Scenario scenario;    ///< from scenario.yaml
  std::vector<double> times_s;  ///< sample times, strictly increasing
  std::size_t robot_count{0};
  std::vector<RobotSample> samples;  ///< times_s.size() * robot_count, by time then robot
  bool logged_axle{false};           ///< trajectory.csv had axle_x_m, axle_y_m (physics runs)
  std::vector<std::string> notes;    ///< things worth telling the user (e.g. a dropped partial row block)

  double start_s() const { return times_s.front(); }
  double end_s() const { return times_s.back(); }
  /// Sample k of robot i (0-based); unchecked.
  const RobotSample& sample(std::size_t k, std::size_t robot) const { return samples[k * robot_count + robot]; }
  /// Whether t_s lies in [start_s, end_s] (with a 1e-9 relative slack).
  bool covers(double t_s) const;
  /// t_s clamped to [start_s, end_s] when covers(t_s); throws PictureInputError naming the run's
  /// time range otherwise.
  double checked_time(double t_s) const;
  /// Robot i at time t_s: P linear between the neighbouring samples, the heading along the shorter
  /// arc, the axle centre P - L (cos, sin) (or, when logged, P minus the interpolated offset
  /// P - axle); exact at sample times. Requires covers(t_s) (it clamps otherwise).
  RobotSample pose_at(std::size_t robot, double t_s) const;
};

/// Reads dir/scenario.yaml and dir/trajectory.csv. Throws RunFolderError with one clear message:
/// missing folder, no scenario.yaml (or one that does not load), no or empty trajectory.csv, rows
/// with the wrong number of fields, non-numbers, unknown robots, decreasing times
/// ("<dir>/trajectory.csv:<line>: ..."). An incomplete last block of rows (a run cut short while
/// writing) is dropped with a note.
RunFolderContents read_run_folder(const std::filesystem::path& dir);

/// The angle a + t (b - a) along the shorter arc from a to b (rad).
double interpolate_angle(double a_rad, double b_rad, double t);

/// The run's controller as captions and plots name it: controller.type, and the barrier
/// certificates' pipeline when it is not the default ("barrier_certificate (robotarium)").
std::string controller_label(const RunFolderContents& log);

}  // namespace hybridnav::engine
