#pragma once
// The sense step of a stepped run, both modes: the true poses of the points P at a tick ->
// sensor noise and delay -> [a pose estimator] -> the observation the controller reads. Physics
// runs draw seeded Gaussian noise on position and heading (noise.sensing: pose_sigma_m, heading_sigma_rad;
// streams "pose/i", "heading/i") and delay it by noise.delay_ticks ticks; the kinematic mode
// senses exactly (no noise, no delay). An estimator, when set, turns the measurement into the
// observation (engine/sense_stage.hpp is where a pose filter goes in).

#include "common/random_streams.hpp"
#include "worlds/scenario.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace hybridnav::engine {

/// A tick's sensing as the estimator sees it (valid during the call only).
struct SenseInput {
  std::uint64_t tick{0};
  double t_s{0.0};
  std::span<const double> true_positions;  ///< true P (x1, y1, ...) (m); only the simulator knows them
  std::span<const double> true_headings;   ///< (rad)
};

/// Turns the measured poses of a tick into the poses the controller reads (a pose filter).
/// Called once per sensed tick, in tick order; it may keep state (the run owns none of it).
class PoseEstimator {
 public:
  virtual ~PoseEstimator() = default;
  /// positions (m) and headings (rad) hold the measurement (noisy, delayed); overwrite them
  /// with the estimate.
  virtual void estimate(const SenseInput& input, std::span<double> positions, std::span<double> headings) = 0;
};

/// The sense step of one run: measurement (noise, delay), then the estimator.
class SenseStage {
 public:
  /// n robots; streams derived from seed (only drawn from when a sigma is not 0). noise: the
  /// scenario's noise.sensing in physics mode, none (SensingNoise{}) in kinematic mode.
  SenseStage(std::size_t n, std::uint64_t seed, const worlds::SensingNoise& noise);

  /// Senses tick input.tick from the true poses: the observation (positions(), headings()).
  void sense(const SenseInput& input);
  /// The observation of the last sensed tick: what the controller reads (m, rad).
  std::span<const double> positions() const { return pos_; }
  std::span<const double> headings() const { return theta_; }
  /// Sets the estimator between measurement and controller (nullptr: none; not owned).
  void set_estimator(PoseEstimator* estimator) { estimator_ = estimator; }

 private:
  std::size_t n_{0};
  worlds::SensingNoise noise_;
  std::vector<common::GaussianStream> pose_noise_, heading_noise_;
  std::vector<std::vector<double>> ring_;  // measurements of the last delay + 1 ticks: positions then headings
  std::size_t ring_head_{0};
  std::vector<double> pos_, theta_;
  PoseEstimator* estimator_{nullptr};
};

}  // namespace hybridnav::engine
