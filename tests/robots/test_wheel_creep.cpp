// The creep (brush-model) wheel-ground contact: the traction law itself, the steady slip under a
// known load against the law's own prediction (three stiffnesses, linear and saturated regime),
// graded slip over a friction sweep, calibration errors and chassis pushes; each for the
// multibody robot (reference profile) and the rigid-body robot (fast profile).

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <limits>

#include "physics_test_helpers.hpp"
#include "robots/physics_world.hpp"

using hybridnav::robots::BodyModel;
using hybridnav::robots::brush_slip_mps;
using hybridnav::robots::brush_traction_N;
using hybridnav::robots::brush_traction_slope;
using hybridnav::robots::ChassisPush;
using hybridnav::robots::PhysicsWorld;
namespace test = hybridnav::test;

namespace {

const char* body_name(BodyModel b) { return b == BodyModel::Multibody ? "multibody" : "rigid"; }

}  // namespace

TEST_CASE("the brush traction law: linear at small slip, saturating at mu N, and its inverse", "[robots][creep]") {
  const double C = 5.0;
  const double muN = 1.0;
  CHECK(brush_traction_N(0.0, C, muN) == 0.0);
  CHECK(brush_traction_N(1e-6, C, muN) == Approx(C * 1e-6).epsilon(1e-5));
  CHECK(brush_traction_slope(0.0, C, muN) == C);
  // Saturated from s = 3 mu N / C on, with zero slope there (C^1).
  CHECK(brush_traction_N(3.0 * muN / C, C, muN) == muN);
  CHECK(brush_traction_N(10.0, C, muN) == muN);
  CHECK(brush_traction_slope(3.0 * muN / C, C, muN) == 0.0);
  CHECK(brush_traction_N(0.1, C, 0.0) == 0.0);
  for (double f : {0.01, 0.1, 0.5, 0.9, 0.99}) {
    const double s = brush_slip_mps(f * muN, C, muN);
    CHECK(brush_traction_N(s, C, muN) == Approx(f * muN).epsilon(1e-12));
  }
  CHECK(brush_slip_mps(muN, C, muN) == std::numeric_limits<double>::infinity());
  // Lower friction, same force: more slip.
  CHECK(brush_slip_mps(0.05, C, 0.3) > brush_slip_mps(0.05, C, 1.0));
}

namespace {

struct SteadySlip {
  double slip_mps{0.0};  ///< mean rim - ground speed of both wheels
  double load_N{0.0};    ///< mean normal load per wheel
  double lateral_mps{0.0};
};

// Straight driving at constant wheel speeds against a constant drag on the chassis (along
// -heading): in steady state each wheel transmits drag / 2.
SteadySlip steady_slip_under_drag(double stiffness, double mu, double drag_N, double dt_s, BodyModel body) {
  auto config = test::single_robot_config(mu);
  config.body_model = body;
  config.ground.slip_stiffness_N_per_mps = stiffness;
  config.dt_s = dt_s;
  hybridnav::robots::PhysicsWorld world(config);
  auto& r = world.robot(0);
  r.command_wheel_speeds(6.0, 6.0);
  SteadySlip out;
  int samples = 0;
  while (world.time_s() < 3.0) {
    const double th = r.pose().theta_rad;
    r.add_chassis_force(-drag_N * std::cos(th), -drag_N * std::sin(th));
    world.step();
    if (world.time_s() < 2.0) continue;
    const auto s = r.state();
    out.slip_mps += 0.5 * (s.left.slip_speed_mps() + s.right.slip_speed_mps());
    out.load_N += 0.5 * (s.left.normal_load_N + s.right.normal_load_N);
    out.lateral_mps += 0.5 * (std::abs(s.left.lateral_speed_mps) + std::abs(s.right.lateral_speed_mps));
    ++samples;
  }
  out.slip_mps /= samples;
  out.load_N /= samples;
  out.lateral_mps /= samples;
  return out;
}

}  // namespace

TEST_CASE("creep: the steady slip under a known load is the brush model's prediction", "[robots][creep]") {
  struct Regime {
    const char* name;
    double mu;
    double force_fraction;  ///< per-wheel traction / (mu N_static)
  };
  const double static_load = 1.0214;  // per wheel, from the body's statics (docs/physics.md)
  const BodyModel body = GENERATE(BodyModel::Multibody, BodyModel::Rigid);
  for (double dt : {0.033 / 16.0, 0.033 / 8.0, 0.033 / 6.0}) {
    for (double C : {2.0, 5.0, 20.0}) {
      for (const Regime& g : {Regime{"linear", 1.0, 0.1}, Regime{"saturated", 0.1, 0.85}}) {
        const double drag = 2.0 * g.force_fraction * g.mu * static_load;
        const SteadySlip s = steady_slip_under_drag(C, g.mu, drag, dt, body);
        const double predicted = brush_slip_mps(0.5 * drag, C, g.mu * s.load_N);
        const double linear = 0.5 * drag / C;
        std::printf(
            "creep %-9s dt %.5f C %4.1f %-9s mu %.1f: load %.4f N, slip %.5f m/s, brush "
            "%.5f (linear %.5f)\n",
            body_name(body), dt, C, g.name, g.mu, s.load_N, s.slip_mps, predicted, linear);
        CAPTURE(body_name(body), dt, C, g.name, s.load_N);
        CHECK(s.slip_mps == Approx(predicted).epsilon(0.02));
        CHECK(s.load_N == Approx(static_load).epsilon(0.1));  // the drag pitches the robot
        CHECK(s.lateral_mps < 1e-4);
        if (std::string(g.name) == "saturated") CHECK(s.slip_mps > 1.3 * linear);
      }
    }
  }
}

namespace {

// Mean slip speed (forward and lateral together) of both wheels on a steady circle.
double circle_slip(double mu, BodyModel body) {
  auto config = test::single_robot_config(mu);
  config.body_model = body;
  hybridnav::robots::PhysicsWorld world(config);
  auto& r = world.robot(0);
  r.command_wheel_speeds(4.0, 12.5);
  double sum = 0.0;
  int samples = 0;
  while (world.time_s() < 4.0) {
    world.step();
    if (world.time_s() < 2.0) continue;
    const auto s = r.state();
    for (const auto* w : {&s.left, &s.right}) sum += std::hypot(w->slip_speed_mps(), w->lateral_speed_mps);
    samples += 2;
  }
  return sum / samples;
}

}  // namespace

TEST_CASE("creep: a friction sweep gives graded slip", "[robots][creep]") {
  const BodyModel body = GENERATE(BodyModel::Multibody, BodyModel::Rigid);
  double previous = 0.0;
  for (double mu : {1.0, 0.5, 0.3, 0.1}) {
    const double slip = circle_slip(mu, body);
    std::printf("circle (4, 12.5) rad/s, %s, mu %.1f: mean slip %.5f m/s\n", body_name(body), mu, slip);
    CHECK(slip > previous);
    if (previous > 0.0) CHECK(slip > 1.005 * previous);
    previous = slip;
  }
}

TEST_CASE("creep: a low-friction patch makes the robot slide", "[robots][creep]") {
  auto config = test::single_robot_config(1.0);
  config.body_model = GENERATE(BodyModel::Multibody, BodyModel::Rigid);
  config.ground.patches.push_back({-0.5, 1.0, -0.5, 0.5, 0.05});
  hybridnav::robots::PhysicsWorld world(config);
  auto& r = world.robot(0);
  r.command_wheel_speeds(12.5, 12.5);  // full speed from rest: more than mu g on the patch
  double peak = 0.0;
  while (world.time_s() < 0.1) {
    world.step();
    peak = std::max(peak, r.left_wheel().slip_speed_mps());
    // At most mu N (of the last step's load, which the traction used).
    if (world.time_s() > 0.02) CHECK(std::abs(r.left_wheel().traction_forward_N) <= 0.05 * 1.2);
  }
  CHECK(peak > 0.15);
  CHECK(r.left_wheel().friction == Approx(0.05));
  CHECK(r.left_wheel().slip_speed_mps() > 0.1);  // still sliding after 0.1 s
}

TEST_CASE("calibration errors: the built robot has the actual radii and axle", "[robots][calibration]") {
  auto config = test::single_robot_config(1.0);
  config.body_model = GENERATE(BodyModel::Multibody, BodyModel::Rigid);
  config.calibrations.push_back({1.02, 0.99, 1.03});
  hybridnav::robots::PhysicsWorld world(config);
  auto& r = world.robot(0);
  CHECK(r.actual_wheel_radius_m(0) == Approx(0.016 * 1.02));
  CHECK(r.actual_wheel_radius_m(1) == Approx(0.016 * 0.99));
  CHECK(r.actual_axle_length_m() == Approx(0.105 * 1.03));
  CHECK(r.params().wheel_radius_m == 0.016);  // the nominal body is unchanged
  // Equal wheel speeds: the robot turns right at (r_R - r_L) w / axle_actual.
  r.command_wheel_speeds(6.0, 6.0);
  const auto m = test::measure_mean_twist(world, 0, 1.0, 4.0);
  const double w_expected = (0.99 - 1.02) * 0.016 * 6.0 / (0.105 * 1.03);
  const double v_expected = (0.99 + 1.02) * 0.016 * 6.0 / 2.0;
  CHECK(m.omega_radps == Approx(w_expected).epsilon(0.02));
  CHECK(m.v_mps == Approx(v_expected).epsilon(0.01));

  config.calibrations[0].axle_length_scale = 0.0;
  CHECK_THROWS_WITH(hybridnav::robots::PhysicsWorld(config), Catch::Contains("calibration factor 0"));
}

TEST_CASE("a push is an impulse on the chassis", "[robots][push]") {
  auto config = test::single_robot_config(1.0);
  config.body_model = GENERATE(BodyModel::Multibody, BodyModel::Rigid);
  hybridnav::robots::PhysicsWorld world(config);
  for (int k = 0; k < 50; ++k) world.step();  // settle the contact loads
  world.schedule_push({world.time_s() + 0.01, 0, 0.0, 0.027, false});
  const double mass = 0.27;
  double vy_after = 0.0;
  for (int k = 0; k < 10; ++k) {
    world.step();
    const auto applied = world.take_applied_pushes();
    if (!applied.empty()) {
      REQUIRE(applied.size() == 1);
      CHECK(applied[0].impulse_y_Ns == 0.027);
      vy_after = world.robot(0).state().left.lateral_speed_mps;  // heading +x: left is +y
      break;
    }
  }
  // 0.027 N s on 0.27 kg: 0.1 m/s sideways (less what the wheels' traction takes in one step).
  CHECK(vy_after == Approx(0.027 / mass).epsilon(0.1));
  CHECK_THROWS(world.schedule_push({1.0, 5, 0.0, 0.0, false}));
}

TEST_CASE("the planar body: steady slip of the brush law on quasi-static loads", "[robots][creep][planar]") {
  // Not used by a profile (docs/physics.md): checked so that it stays a working benchmark body.
  const double drag = 0.2;
  const SteadySlip s = steady_slip_under_drag(5.0, 1.0, drag, 0.033 / 8.0, BodyModel::Planar);
  CHECK(s.slip_mps == Approx(brush_slip_mps(0.5 * drag, 5.0, s.load_N)).epsilon(0.02));
  CHECK(s.load_N == Approx(0.9698).epsilon(0.01));  // the drag's moment unloads the wheels
  CHECK(s.lateral_mps < 1e-4);
}
