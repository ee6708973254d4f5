#pragma once
// Physics-mode robustness inputs the controller does not know about, and what they did:
// per-run calibration errors of each robot's wheels and axle, scripted and random pushes on
// the chassis, and the realized wheel slip. Every random draw comes from its own stream of the
// run's seed ("calibration/<robot>/...", "push/<robot>"), so runs replay bit for bit.

#include "engine/run_summary.hpp"
#include "robots/physics_world.hpp"
#include "worlds/scenario.hpp"

#include <string>
#include <vector>

namespace hybridnav::engine {

/// Each robot's actual wheel radii and axle length as factors of the nominal ones:
/// 1 + e, e ~ N(0, noise.wheel_radius_sigma) per wheel and N(0, noise.axle_length_sigma) per axle,
/// clamped to [0.5, 1.5]; streams calibration/<i>/wheel_radius/{left,right} and
/// calibration/<i>/axle_length (i from 1). Empty when both sigmas are 0 (nominal bodies).
[[nodiscard]] std::vector<robots::BodyCalibration> draw_calibration_errors(const worlds::Scenario& s);

/// The scripted disturbances and the random pushes (a Poisson process of rate
/// noise.push_rate_per_s per robot, magnitude noise.push_impulse_Ns, direction uniform in
/// [0, 2 pi); stream push/<i>) up to the end of the run, in time order.
[[nodiscard]] std::vector<robots::ChassisPush> plan_pushes(const worlds::Scenario& s);

/// Schedules plan_pushes(s) in the world.
void schedule_pushes(const worlds::Scenario& s, robots::PhysicsWorld& world);

/// The detail text of a push event: "robot 2: impulse (0.01, 0) N s (scripted)".
[[nodiscard]] std::string push_detail(const robots::ChassisPush& p);

/// Per-robot wheel slip statistics, sampled once per control tick. Slip ratio of a wheel:
/// |rim - ground| / max(|rim|, |ground|) (longitudinal) and |lateral| / max(|rim|, |ground|)
/// (lateral, the wheel centre's sideways speed), counted only while max(|rim|, |ground|) is at
/// least kMinSpeed_mps.
class SlipMonitor {
 public:
  static constexpr double kMinSpeed_mps = 0.01;
  explicit SlipMonitor(std::size_t robots) : robots_(robots) {}
  /// Samples both wheels of one robot (index from 0) from its state this tick.
  void sample(std::size_t robot, const robots::RobotState& st);
  /// Mean and max slip ratios and sample counts of each robot (robots from 1).
  [[nodiscard]] std::vector<WheelSlipStats> summary() const;

 private:
  struct Stats {
    double sum{0.0};
    double max{0.0};
    double lateral_sum{0.0};
    double lateral_max{0.0};
    std::uint64_t samples{0};
  };
  std::vector<Stats> robots_;
};

/// The summary's "robustness": the contact model, the realized slip per robot, the drawn
/// calibration errors and the pushes applied (pushes: every push the world applied).
[[nodiscard]] RobustnessSummary robustness_summary(const robots::PhysicsWorld& world, const SlipMonitor& slip,
                                                   const std::vector<robots::ChassisPush>& pushes);

}  // namespace hybridnav::engine
