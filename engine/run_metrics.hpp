#pragma once
// What a run measures from the true positions of the controlled points P: distances between
// robots, clearances from obstacles, barrier sign changes (collisions), V and convergence,
// laps, and the jumps of k. Shared by the kinematic and the physics loop.

#include "controller/boundary_shape.hpp"
#include "controller/navigation_field.hpp"
#include "controller/navigation_model.hpp"
#include "engine/run_metrics_distance.hpp"
#include "engine/run_output.hpp"
#include "engine/run_summary.hpp"
#include "worlds/scenario.hpp"

#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace hybridnav::engine {

/// The least pair distance and obstacle clearance over some observations (a row of timeseries.csv).
struct ObservationWindow {
  std::size_t observations{0};                                          ///< how many observations it covers
  double min_pair_distance_m{std::numeric_limits<double>::infinity()};  ///< least |P_i - P_j| (m); inf: < 2 robots
  std::size_t pair_a{0}, pair_b{0};                                     ///< 0-based robots of that pair (a < b)
  double min_clearance_m{std::numeric_limits<double>::infinity()};      ///< least distance_m clearance (m); inf: none
  std::size_t obstacle{0};                                              ///< 0-based obstacle of that clearance
};

/// V and the least pair distance at every observation of a run (for plots; Python's run()).
struct RunSeries {
  std::vector<double> t_s;                  ///< observation times (s)
  std::vector<double> V;                    ///< V at the true positions
  std::vector<double> min_pair_distance_m;  ///< the closest pair of points P (m); empty series for one robot
  std::vector<double> target_distance_m;    ///< the largest robot's first-order distance to its targets (m)
};

/// The share of timing.duration_s that every robot's target distance must stay below
/// timing.convergence_tolerance_m, at the end, for a run to count as converged (convergence_hold_s).
inline constexpr double kConvergenceHoldFraction = 0.05;

/// The hold time of the convergence test (s): kConvergenceHoldFraction of the scenario's
/// timing.duration_s. A run has converged when it completed and every robot's first-order distance
/// to its target set (TargetDistance) stayed at most timing.convergence_tolerance_m at every
/// observation from time_to_converge_s to the end of the run, and that stretch lasted at least
/// this long (docs/outputs.md).
double convergence_hold_s(const worlds::Scenario& scenario);

/// Accumulates the metrics of one run.
class RunMetrics {
 public:
  RunMetrics(const worlds::Scenario& scenario, const controller::NavigationModel& model);

  /// Observes the true P positions (x1, y1, ..., xN, yN; m) at time t; appends a "collision"
  /// event for every barrier factor that changes sign from free to not free.
  void observe(double t_s, std::span<const double> positions, std::vector<RunEvent>& events);
  /// The minima of the observations since the last reset_window() (the ones the summary's
  /// min_pair_distance_m and min_obstacle_clearance_m are the least of).
  const ObservationWindow& window() const { return window_; }
  /// Starts a new window (after a timeseries row is written).
  void reset_window() { window_ = ObservationWindow{}; }
  /// The same minima at one state P (m) without recording it (rows between two observations).
  ObservationWindow measure(std::span<const double> positions) const;
  /// Also appends every observation to series (which must outlive the metrics); nullptr: none.
  void record_series(RunSeries* series) { series_ = series; }
  /// Records a jump (and its event).
  void record_jump(const JumpRecord& jump, std::vector<RunEvent>& events);

  double last_V() const { return last_V_; }
  /// The largest robot's first-order distance to its target set at the last observation (m).
  double last_target_distance_m() const { return last_distance_; }
  /// Each robot's first-order distance to its target set at the last observation (m).
  std::span<const double> target_distances_m() const { return robot_distance_; }
  /// The largest target distance at positions (m) without recording it; robot: the farthest (0-based).
  double measure_target_distance(std::span<const double> positions, std::size_t& robot);
  /// The time of the last observation (0 before the first).
  double last_t() const { return last_t_; }
  std::size_t collisions() const { return collisions_; }
  const std::vector<JumpRecord>& jumps() const { return jumps_; }
  /// Every robot's target distance has been at most timing.convergence_tolerance_m at every
  /// observation for at least the hold time (convergence_hold_s) up to the last observation. Says nothing about whether
  /// the run failed. Never without targets (controller.type external with no patrol or formation: V is 0 always).
  bool converged() const { return has_targets() && below_ && last_t_ - converge_since_s_ >= hold_s_; }
  /// Whether the scenario has a target set (else V, final_V and convergence say nothing).
  bool has_targets() const { return model_.s > 0; }
  /// The first time after which every target distance stayed within the tolerance (NaN-free: negative when not
  /// converged).
  double time_to_converge_s() const { return converged() ? converge_since_s_ : -1.0; }
  /// The hold time this run's convergence test needs (s).
  double hold_s() const { return hold_s_; }

  /// The mean over robots of each P's path length (between successive observations) divided by
  /// the observed time (m/s); nullopt before two observations at different times.
  std::optional<double> mean_speed_mps() const;

  /// Fills its part of the summary: jumps, min_pair_distance_m, min_pair_margin_m, obstacle
  /// clearances, collisions, final_V, final_target_distance_m, target_distance_m, converged,
  /// convergence_tolerance_m, convergence_hold_s, time_to_converge_s, mean_speed_mps, laps. A run that did not complete
  /// (completed false: status failed) has not converged, whatever V did.
  void write_summary(RunSummary& summary, double sim_time_s, bool completed) const;

 private:
  const controller::NavigationModel& model_;
  double tolerance_m_;
  double hold_s_;
  double laps_cx_, laps_cy_;
  std::vector<controller::BoundaryShape> shapes_;
  std::vector<controller::Polynomial> boundaries_;
  std::vector<double> factors_;
  std::vector<char> factor_free_;
  TargetDistance distance_;
  std::vector<double> robot_distance_;  // per robot, at the last observation (m)
  std::vector<double> scratch_distance_;
  std::size_t collisions_{0};
  double min_pair_distance_{std::numeric_limits<double>::infinity()};
  double min_pair_margin_{std::numeric_limits<double>::infinity()};
  std::size_t min_pair_i_{0}, min_pair_j_{0};
  double min_pair_t_{0.0};
  std::vector<double> min_clearance_;  // per obstacle
  std::vector<std::size_t> min_clearance_robot_;
  std::vector<double> min_clearance_t_;
  double last_V_{std::numeric_limits<double>::infinity()};
  double last_distance_{std::numeric_limits<double>::infinity()};
  double last_t_{0.0};
  double converge_since_s_{0.0};
  bool below_{false};
  std::vector<double> angle_, start_angle_;
  std::vector<double> last_x_;       // the previous observation (x1, y1, ...)
  std::vector<double> path_length_;  // per robot (m)
  double first_t_{0.0};
  bool first_{true};
  std::vector<JumpRecord> jumps_;
  ObservationWindow window_;
  RunSeries* series_{nullptr};
};

}  // namespace hybridnav::engine
