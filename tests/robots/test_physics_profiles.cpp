// The fast physics profile against the reference one: the same open-loop wheel commands
// (accelerations, turns, spins, reversing, pushing into a wall) replayed for 60 s in both.
// Criterion (docs/physics.md): final poses within 1 cm, per-tick forward speed and yaw rate
// within 1 % of the speed scale, except in the 3 ticks from the onset of a contact (an impact),
// whose speed difference is reported.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "physics_test_helpers.hpp"
#include "robots/physics_world.hpp"
#include "worlds/scenario.hpp"

using hybridnav::robots::PhysicsWorld;
using hybridnav::robots::PhysicsWorldSettings;
namespace test = hybridnav::test;
namespace worlds = hybridnav::worlds;

namespace {

constexpr double kPeriod = 0.033;
constexpr double kDuration = 60.0;

hybridnav::robots::PhysicsWorldSettings profile_world(int substeps, int iterations, worlds::WheelContactModel model,
                                                      hybridnav::robots::BodyModel body) {
  hybridnav::robots::PhysicsWorldSettings c;
  c.body_model = body;
  c.arena = {-2.0, 2.0, -2.0, 2.0, 0.1, 0.05, true};
  c.ground.contact_model = model;
  c.robots.push_back({"a", {}, {-1.0, -1.0, 0.0}});
  c.robots.push_back({"b", {}, {1.0, 1.0, 3.0}});
  c.robots.push_back({"c", {}, {1.8, -1.0, 0.0}});  // 0.145 m from the x_max wall
  c.dt_s = kPeriod / substeps;
  c.solver_iterations = iterations;
  return c;
}

// Unicycle command (v, w) of robot i at tick k: 3 s segments of steps, ramps, turns and spins;
// robot c drives into the wall at x = 2, pushes for a while and backs off.
std::pair<double, double> command(std::size_t i, std::uint64_t k) {
  const double t = static_cast<double>(k) * kPeriod;
  const int seg = static_cast<int>(t / 3.0);
  const double u = t / 3.0 - seg;
  if (i == 2) {
    switch (seg % 4) {
      case 0:
        return {0.06, 0.0};  // towards the wall, then pushing against it
      case 1:
        return {0.03, 0.0};
      case 2:
        return {-0.04 * u, 0.3};  // ramp back, turning
      default:
        return {-0.02, -0.3};
    }
  }
  const double sign = i == 0 ? 1.0 : -1.0;
  switch (seg % 6) {
    case 0:
      return {0.15, 0.0};
    case 1:
      return {0.1, sign * 1.0};
    case 2:
      return {0.0, sign * 2.0};
    case 3:
      return {0.2 * u, -sign * 0.8};  // ramp
    case 4:
      return {-0.08, 0.0};
    default:
      return {0.05 + 0.1 * std::sin(6.0 * u), sign * 0.5};
  }
}

struct Replay {
  std::vector<hybridnav::worlds::Pose2> final_poses;
  std::vector<std::vector<std::pair<double, double>>> twist;  ///< [tick][robot] = (v, w)
  std::vector<std::vector<bool>> impact;                      ///< [tick][robot]: a contact began in the last 3 ticks
  int wall_contact_ticks{0};
};

Replay replay(const hybridnav::robots::PhysicsWorldSettings& config) {
  hybridnav::robots::PhysicsWorld world(config);
  const int substeps = static_cast<int>(std::lround(kPeriod / config.dt_s));
  const auto ticks = static_cast<std::uint64_t>(std::llround(kDuration / kPeriod));
  Replay out;
  std::vector<bool> was_touching(world.robot_count(), false);
  std::vector<int> onset(world.robot_count(), -1);
  for (std::uint64_t k = 0; k < ticks; ++k) {
    for (std::size_t i = 0; i < world.robot_count(); ++i) {
      const auto [v, w] = command(i, k);
      const double half = 0.5 * w * 0.105;
      world.robot(i).command_wheel_speeds((v - half) / 0.016, (v + half) / 0.016);
    }
    bool wall = false;
    std::vector<bool> touching(world.robot_count(), false);
    for (int s = 0; s < substeps; ++s) {
      world.step();
      wall = wall || !world.contacts().empty();
      for (const auto& c : world.contacts()) touching[c.robot_a] = true;
    }
    out.wall_contact_ticks += wall ? 1 : 0;
    out.impact.emplace_back(world.robot_count(), false);
    for (std::size_t i = 0; i < world.robot_count(); ++i) {
      if (touching[i] && !was_touching[i]) onset[i] = static_cast<int>(k);
      out.impact.back()[i] = onset[i] >= 0 && static_cast<int>(k) - onset[i] < 3;
    }
    was_touching = touching;
    out.twist.emplace_back();
    for (std::size_t i = 0; i < world.robot_count(); ++i) {
      const auto st = world.robot(i).state();
      out.twist.back().emplace_back(st.forward_speed_mps, st.yaw_rate_radps);
    }
  }
  for (std::size_t i = 0; i < world.robot_count(); ++i) out.final_poses.push_back(world.robot(i).pose());
  return out;
}

}  // namespace

TEST_CASE("the fast profile replays the reference within 1 cm and 1 % of speed", "[robots][profiles]") {
  using hybridnav::robots::BodyModel;
  using worlds::WheelContactModel;
  const Replay ref = replay(profile_world(worlds::kReferenceSubsteps, worlds::kReferenceSolverIterations,
                                          WheelContactModel::Creep, BodyModel::Multibody));
  const Replay fast = replay(
      profile_world(worlds::kFastSubsteps, worlds::kFastSolverIterations, WheelContactModel::Creep, BodyModel::Rigid));
  REQUIRE(ref.wall_contact_ticks > 100);  // robot c really pushed against the wall
  double max_pose = 0.0;
  for (std::size_t i = 0; i < ref.final_poses.size(); ++i) {
    const double d =
        std::hypot(ref.final_poses[i].x_m - fast.final_poses[i].x_m, ref.final_poses[i].y_m - fast.final_poses[i].y_m);
    std::printf("profiles: robot %zu final pose differs by %.2f mm, heading %.2e rad\n", i, 1e3 * d,
                test::wrap_angle(ref.final_poses[i].theta_rad - fast.final_poses[i].theta_rad));
    max_pose = std::max(max_pose, d);
  }
  // Per tick: |v_fast - v_ref| against 1 % of the speed scale max(|v_ref|, 0.1 m/s), and
  // |w_fast - w_ref| * (axle / 2) likewise (the wheels' share of the yaw rate).
  double worst_v = 0.0;
  double worst_w = 0.0;
  double worst_impact = 0.0;
  std::pair<std::size_t, std::size_t> worst_v_at{0, 0};  // tick, robot
  double sum_v = 0.0;
  std::size_t samples = 0;
  for (std::size_t k = 0; k < ref.twist.size(); ++k) {
    for (std::size_t i = 0; i < ref.twist[k].size(); ++i) {
      const double scale = std::max(std::abs(ref.twist[k][i].first), 0.1);
      const double ev = std::abs(fast.twist[k][i].first - ref.twist[k][i].first) / scale;
      const double ew = 0.0525 * std::abs(fast.twist[k][i].second - ref.twist[k][i].second) / scale;
      if (ref.impact[k][i]) {  // a contact began within the last 3 ticks: reported apart
        worst_impact = std::max(worst_impact, ev);
        continue;
      }
      if (ev > worst_v) {
        worst_v_at = {k, i};
        worst_v = ev;
      }
      worst_w = std::max(worst_w, ew);
      sum_v += ev;
      ++samples;
    }
  }
  std::printf(
      "profiles: max pose difference %.2f mm; per-tick speed error max %.3f %%, mean %.4f %%; "
      "yaw-rate error max %.3f %%; at contact onsets max %.2f %%; wall-contact ticks %d / %d\n",
      1e3 * max_pose, 100 * worst_v, 100 * sum_v / static_cast<double>(samples), 100 * worst_w, 100 * worst_impact,
      ref.wall_contact_ticks, fast.wall_contact_ticks);
  {
    const auto [k, i] = worst_v_at;
    std::printf("profiles: largest speed error at t = %.3f s, robot %zu: v %.5f (reference %.5f) m/s\n",
                static_cast<double>(k + 1) * kPeriod, i, fast.twist[k][i].first, ref.twist[k][i].first);
  }
  CHECK(max_pose <= 0.01);
  CHECK(worst_v <= 0.01);
  CHECK(worst_w <= 0.01);
}
