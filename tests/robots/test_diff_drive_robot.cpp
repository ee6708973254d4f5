// Tests of the differential-drive robot body: saturation, validation, command tracking, wheel
// slip against the Coulomb friction prediction, and the motor impulse cap.

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "controller/unicycle.hpp"
#include "robots/diff_drive_robot.hpp"
#include "robots/physics_world.hpp"
#include "tests/robots/physics_test_helpers.hpp"

using hybridnav::robots::PhysicsWorld;
using hybridnav::robots::saturate_wheel_speeds;
using hybridnav::robots::validate_body_params;
using hybridnav::worlds::RobotBodySettings;

namespace {
// Wheel speeds of a body twist: controller::wheel_speeds, the one the control loop uses.
hybridnav::controller::WheelSpeeds unicycle_to_wheel_speeds(double v, double w, const RobotBodySettings& p) {
  return hybridnav::controller::wheel_speeds({v, w}, p.wheel_radius_m, p.axle_length_m);
}
}  // namespace
namespace test = hybridnav::test;

TEST_CASE("saturate_wheel_speeds clips each wheel independently and reports it", "[robots]") {
  const auto inside = saturate_wheel_speeds(3.0, -12.5, 12.5);
  CHECK(inside.left_radps == 3.0);
  CHECK(inside.right_radps == -12.5);
  CHECK_FALSE(inside.clipped());

  const auto high = saturate_wheel_speeds(20.0, 5.0, 12.5);
  CHECK(high.left_radps == 12.5);
  CHECK(high.right_radps == 5.0);
  CHECK(high.left_clipped);
  CHECK_FALSE(high.right_clipped);
  CHECK(high.clipped());

  // Per-wheel clipping does not preserve the ratio: the other wheel is untouched.
  const auto low = saturate_wheel_speeds(-1.0, -30.0, 12.5);
  CHECK(low.left_radps == -1.0);
  CHECK(low.right_radps == -12.5);
  CHECK(low.right_clipped);

  const auto inf = saturate_wheel_speeds(INFINITY, -INFINITY, 12.5);
  CHECK(inf.left_radps == 12.5);
  CHECK(inf.right_radps == -12.5);

  CHECK_THROWS_AS(saturate_wheel_speeds(NAN, 0.0, 12.5), std::invalid_argument);
  CHECK_THROWS_AS(saturate_wheel_speeds(0.0, 0.0, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(saturate_wheel_speeds(0.0, 0.0, -1.0), std::invalid_argument);
}

TEST_CASE("unicycle_to_wheel_speeds follows the differential-drive kinematics", "[robots]") {
  RobotBodySettings p;  // r = 0.016 m, axle = 0.105 m
  const auto w = unicycle_to_wheel_speeds(0.1, 1.0, p);
  CHECK(w.right_radps == Approx((0.1 + 1.0 * 0.105 / 2.0) / 0.016));
  CHECK(w.left_radps == Approx((0.1 - 1.0 * 0.105 / 2.0) / 0.016));
}

TEST_CASE("body parameters are validated with the parameter's name and value", "[robots]") {
  CHECK_NOTHROW(validate_body_params(RobotBodySettings{}));
  const std::vector<std::pair<const char*, double RobotBodySettings::*>> positive = {
      {"chassis_radius_m", &RobotBodySettings::chassis_radius_m},
      {"chassis_height_m", &RobotBodySettings::chassis_height_m},
      {"chassis_mass_kg", &RobotBodySettings::chassis_mass_kg},
      {"wheel_radius_m", &RobotBodySettings::wheel_radius_m},
      {"wheel_mass_kg", &RobotBodySettings::wheel_mass_kg},
      {"axle_length_m", &RobotBodySettings::axle_length_m},
      {"caster_radius_m", &RobotBodySettings::caster_radius_m},
      {"wheel_speed_max_radps", &RobotBodySettings::wheel_speed_max_radps},
      {"wheel_torque_max_Nm", &RobotBodySettings::wheel_torque_max_Nm},
      {"v_max_mps", &RobotBodySettings::v_max_mps},
      {"omega_max_radps", &RobotBodySettings::omega_max_radps},
  };
  for (const auto& [name, member] : positive) {
    for (const double bad : {0.0, -0.5, std::nan("")}) {
      RobotBodySettings p;
      p.*member = bad;
      INFO(name << " = " << bad);
      try {
        validate_body_params(p);
        FAIL("no exception");
      } catch (const std::invalid_argument& e) {
        const std::string msg = e.what();
        INFO(msg);
        CHECK(test::contains(msg, name));
        if (bad == -0.5) CHECK(test::contains(msg, "-0.5"));
      }
    }
  }
  RobotBodySettings com_beyond_caster;
  com_beyond_caster.chassis_com_x_m = -0.05;
  CHECK_THROWS_WITH(validate_body_params(com_beyond_caster), Catch::Contains("chassis_com_x_m"));
  RobotBodySettings com_in_front;
  com_in_front.chassis_com_x_m = 0.01;  // caster behind, COM in front: tips forward
  CHECK_THROWS_WITH(validate_body_params(com_in_front), Catch::Contains("chassis_com_x_m"));
  RobotBodySettings negative_clearance;
  negative_clearance.chassis_clearance_m = -0.001;
  CHECK_THROWS_WITH(validate_body_params(negative_clearance), Catch::Contains("chassis_clearance_m"));
}

TEST_CASE("the robot starts at the given axle pose and stays put without a command", "[robots]") {
  hybridnav::robots::PhysicsWorld world(test::single_robot_config(1.0, {0.3, -0.2, 2.5}));
  auto& r = world.robot(0);
  const auto p0 = r.pose();
  CHECK(p0.x_m == Approx(0.3).margin(1e-12));
  CHECK(p0.y_m == Approx(-0.2).margin(1e-12));
  CHECK(p0.theta_rad == Approx(2.5).margin(1e-12));
  CHECK(r.origin_height_m() == Approx(0.0).margin(1e-12));
  for (int k = 0; k < 485; ++k) world.step();  // 1 s
  const auto p1 = r.pose();
  CHECK(p1.x_m == Approx(0.3).margin(1e-6));
  CHECK(p1.y_m == Approx(-0.2).margin(1e-6));
  CHECK(p1.theta_rad == Approx(2.5).margin(1e-6));
  CHECK(std::abs(r.origin_height_m()) < 1e-4);  // resting on the ground, not sinking
  CHECK(r.tilt_rad() < 1e-3);                   // resting on wheels and caster
  const auto s = r.state();
  CHECK(std::abs(s.left.omega_radps) < 1e-6);
  CHECK(std::abs(s.forward_speed_mps) < 1e-6);
}

TEST_CASE("the robot tracks unicycle commands within 1 % at the default dt", "[robots][tracking]") {
  struct Case {
    double v;
    double w;
  };
  for (const Case c : {Case{0.15, 0.0}, Case{0.0, 2.0}, Case{0.1, 1.0}}) {
    hybridnav::robots::PhysicsWorld world(test::coulomb(test::single_robot_config()));
    REQUIRE(world.dt_s() == 0.033 / 16.0);
    REQUIRE(world.solver_iterations() == 10);
    auto& r = world.robot(0);
    const auto ws = unicycle_to_wheel_speeds(c.v, c.w, r.params());
    REQUIRE_FALSE(r.command_wheel_speeds(ws.left_radps, ws.right_radps).clipped());
    const auto m = test::measure_mean_twist(world, 0, 0.5, 5.0);
    std::printf("tracking (v, w) = (%.2f, %.2f): mean v = %.6f m/s, mean w = %.6f rad/s\n", c.v, c.w, m.v_mps,
                m.omega_radps);
    INFO("command v = " << c.v << ", w = " << c.w << "; measured v = " << m.v_mps << ", w = " << m.omega_radps);
    if (c.v != 0.0) {
      CHECK(std::abs(m.v_mps - c.v) <= 0.01 * std::abs(c.v));
    } else {
      CHECK(std::abs(m.v_mps) <= 1e-3);  // 1 % of the 0.1 m/s scale
    }
    if (c.w != 0.0) {
      CHECK(std::abs(m.omega_radps - c.w) <= 0.01 * std::abs(c.w));
    } else {
      CHECK(std::abs(m.omega_radps) <= 1e-2 * 0.1);
    }
  }
}

TEST_CASE("a wheel command above the limit is clipped, reported, and the wheel obeys the limit", "[robots]") {
  hybridnav::robots::PhysicsWorld world(test::single_robot_config());
  auto& r = world.robot(0);
  const auto cmd = r.command_wheel_speeds(20.0, -30.0);
  CHECK(cmd.left_clipped);
  CHECK(cmd.right_clipped);
  CHECK(cmd.left_radps == r.params().wheel_speed_max_radps);
  CHECK(cmd.right_radps == -r.params().wheel_speed_max_radps);
  CHECK(r.last_command().left_radps == cmd.left_radps);
  for (int k = 0; k < 485; ++k) world.step();
  const auto s = r.state();
  CHECK(s.left.omega_radps == Approx(12.5).epsilon(0.01));
  CHECK(s.right.omega_radps == Approx(-12.5).epsilon(0.01));
  // Turning in place at the wheel limit: w = 2 r wmax / axle.
  CHECK(s.yaw_rate_radps == Approx(-2.0 * 0.016 * 12.5 / 0.105).epsilon(0.01));
  const auto ok = r.command_wheel_speeds(12.5, -12.5);
  CHECK_FALSE(ok.clipped());
}

namespace {

struct SlipRun {
  double slip_distance_m{0.0};  ///< integral of the mean |rim - ground| speed of both wheels
  double peak_slip_mps{0.0};
  double accel_mps2{0.0};        ///< forward acceleration, t in 20..60 ms
  double early_accel_mps2{0.0};  ///< forward acceleration, t in 2..12 ms (slipping at any mu <= 1)
};

// Step command from rest to 0.15 m/s straight; measures slip over the first 0.5 s.
SlipRun run_slip(const hybridnav::robots::PhysicsWorldSettings& config) {
  hybridnav::robots::PhysicsWorld world(config);
  auto& r = world.robot(0);
  const auto ws = unicycle_to_wheel_speeds(0.15, 0.0, r.params());
  r.command_wheel_speeds(ws.left_radps, ws.right_radps);
  SlipRun out;
  double v2 = 0.0;
  double t2 = 0.0;
  double v12 = 0.0;
  double t12 = 0.0;
  double v20 = 0.0;
  double t20 = 0.0;
  double v60 = 0.0;
  double t60 = 0.0;
  while (world.time_s() < 0.5) {
    world.step();
    const auto s = r.state();
    const double slip = 0.5 * (std::abs(s.left.slip_speed_mps()) + std::abs(s.right.slip_speed_mps()));
    out.slip_distance_m += slip * world.dt_s();
    out.peak_slip_mps = std::max(out.peak_slip_mps, slip);
    if (t2 == 0.0 && world.time_s() >= 0.002) {
      t2 = world.time_s();
      v2 = s.forward_speed_mps;
    }
    if (t12 == 0.0 && world.time_s() >= 0.012) {
      t12 = world.time_s();
      v12 = s.forward_speed_mps;
    }
    if (t20 == 0.0 && world.time_s() >= 0.02) {
      t20 = world.time_s();
      v20 = s.forward_speed_mps;
    }
    if (t60 == 0.0 && world.time_s() >= 0.06) {
      t60 = world.time_s();
      v60 = s.forward_speed_mps;
    }
  }
  out.accel_mps2 = (v60 - v20) / (t60 - t20);
  out.early_accel_mps2 = (v12 - v2) / (t12 - t2);
  return out;
}

// Quasi-static Coulomb prediction of the forward acceleration while both drive wheels slip:
// the wheels' friction mu * N_w drives the whole robot, and the normal load N_w on the wheels
// drops as the pitching moment m a h moves weight onto the caster behind the axle.
double coulomb_slip_acceleration(const RobotBodySettings& p, double mu, double g) {
  const double m = p.chassis_mass_kg + 2.0 * p.wheel_mass_kg;
  const double zc = p.chassis_clearance_m + 0.5 * p.chassis_height_m;
  const double h = (p.chassis_mass_kg * zc + 2.0 * p.wheel_mass_kg * p.wheel_radius_m) / m;
  const double lc = std::abs(p.caster_offset_m);
  // Caster load: Nc lc = m_c g |x_com| + m a h ; wheel load: Nw = m g - Nc ; m a = mu Nw.
  const double nw0 = m * g - p.chassis_mass_kg * g * std::abs(p.chassis_com_x_m) / lc;
  return mu * nw0 / (m + mu * m * h / lc);
}

}  // namespace

TEST_CASE("lower ground friction gives more wheel slip, as Coulomb friction predicts", "[robots][slip]") {
  const SlipRun high = run_slip(test::coulomb(test::single_robot_config(1.0)));
  const SlipRun low = run_slip(test::coulomb(test::single_robot_config(0.1)));
  std::printf("slip mu=1.0: distance %.5f m, peak %.4f m/s, accel %.3f (2-12 ms) %.3f (20-60 ms) m/s^2\n",
              high.slip_distance_m, high.peak_slip_mps, high.early_accel_mps2, high.accel_mps2);
  std::printf("slip mu=0.1: distance %.5f m, peak %.4f m/s, accel %.3f (2-12 ms) %.3f (20-60 ms) m/s^2\n",
              low.slip_distance_m, low.peak_slip_mps, low.early_accel_mps2, low.accel_mps2);
  CHECK(low.slip_distance_m > 3.0 * high.slip_distance_m);
  CHECK(low.slip_distance_m > 0.005);  // measurable: several millimetres of wheel slip

  // While slipping, the robot accelerates at the friction limit of the configured coefficient.
  const RobotBodySettings p;
  const double a_low = coulomb_slip_acceleration(p, 0.1, 9.81);
  CHECK(low.accel_mps2 == Approx(a_low).epsilon(0.05));
  CHECK(low.early_accel_mps2 == Approx(a_low).epsilon(0.05));
  // At mu = 1 the wheels slip for the first ~30 ms only, at the mu = 1 friction limit.
  const double a_high = coulomb_slip_acceleration(p, 1.0, 9.81);
  CHECK(high.early_accel_mps2 == Approx(a_high).epsilon(0.05));
  CHECK(high.accel_mps2 <= 1.05 * a_high);
  // Once the transient is over, the wheels roll without slipping on either surface.
  hybridnav::robots::PhysicsWorld world(test::coulomb(test::single_robot_config(0.1)));
  world.robot(0).command_wheel_speeds(9.375, 9.375);
  while (world.time_s() < 1.0) world.step();
  CHECK(std::abs(world.robot(0).left_wheel().slip_speed_mps()) < 1e-4);
}

TEST_CASE("a low-friction patch slips like a low-friction ground", "[robots][slip]") {
  auto on_patch = test::single_robot_config(1.0);
  on_patch.ground.patches.push_back({-0.5, 1.0, -0.5, 0.5, 0.1});
  const SlipRun patch = run_slip(on_patch);
  const SlipRun ground = run_slip(test::single_robot_config(0.1));
  CHECK(patch.accel_mps2 == Approx(ground.accel_mps2).epsilon(0.02));
  CHECK(patch.slip_distance_m == Approx(ground.slip_distance_m).epsilon(0.05));
}

TEST_CASE("the motor impulse cap is torque * dt and follows dt changes", "[robots][motor]") {
  auto config = test::single_robot_config(0.0);      // frictionless ground: wheels spin freely
  config.robots[0].body.wheel_torque_max_Nm = 1e-5;  // slow spin-up, measurable over steps
  hybridnav::robots::PhysicsWorld world(config);
  auto& r = world.robot(0);
  const double tau = r.params().wheel_torque_max_Nm;
  const double dt = world.dt_s();
  CHECK(r.motor_max_impulse()[0] == Approx(tau * dt).epsilon(1e-12));
  CHECK(r.motor_max_impulse()[1] == Approx(tau * dt).epsilon(1e-12));

  // Physically: a torque-limited wheel accelerates at tau / I (thin disc, I = m r^2 / 2).
  const double inertia = 0.5 * r.params().wheel_mass_kg * std::pow(r.params().wheel_radius_m, 2);
  const auto spin_rate = [&](int steps) {
    const double w0 = r.left_wheel().omega_radps;
    const double t0 = world.time_s();
    for (int k = 0; k < steps; ++k) world.step();
    return (r.left_wheel().omega_radps - w0) / (world.time_s() - t0);
  };
  r.command_wheel_speeds(12.5, 12.5);
  const double alpha1 = spin_rate(200);
  CHECK(alpha1 == Approx(tau / inertia).epsilon(0.05));

  world.set_time_step(dt / 2.0);
  CHECK(world.dt_s() == dt / 2.0);
  CHECK(r.time_step() == dt / 2.0);
  CHECK(r.motor_max_impulse()[0] == Approx(tau * dt / 2.0).epsilon(1e-12));
  CHECK(r.motor_max_impulse()[1] == Approx(tau * dt / 2.0).epsilon(1e-12));
  const double alpha2 = spin_rate(400);
  CHECK(alpha2 == Approx(tau / inertia).epsilon(0.05));  // same torque at half the step

  r.set_time_step(3.0 * dt);
  CHECK(r.motor_max_impulse()[0] == Approx(tau * 3.0 * dt).epsilon(1e-12));
  CHECK_THROWS_AS(r.set_time_step(0.0), std::invalid_argument);
  CHECK_THROWS_AS(world.set_time_step(-1.0), std::invalid_argument);
}

TEST_CASE("no velocity damping and no sleeping", "[robots]") {
  SECTION("a robot coasting on frictionless ground keeps its speed") {
    auto config = test::single_robot_config(0.0);
    hybridnav::robots::PhysicsWorld world(config);
    btMultiBody* body = world.bullet_world().getMultiBody(0);
    REQUIRE(body == &world.robot(0).multibody());
    body->setBaseVel(btVector3(0.1, 0.0, 0.0));
    for (int k = 0; k < 970; ++k) world.step();  // 2 s; Bullet's default damping loses ~8 %
    CHECK(world.robot(0).state().forward_speed_mps == Approx(0.1).epsilon(1e-6));
    CHECK(world.robot(0).pose().x_m == Approx(0.1 * world.time_s()).epsilon(1e-4));
  }
  SECTION("a robot left still for 5 s still responds to a command") {
    hybridnav::robots::PhysicsWorld world(test::single_robot_config());
    while (world.time_s() < 5.0) world.step();  // Bullet would deactivate it after 2 s
    world.robot(0).command_wheel_speeds(5.0, 5.0);
    while (world.time_s() < 5.5) world.step();
    CHECK(world.robot(0).state().forward_speed_mps == Approx(5.0 * 0.016).epsilon(0.01));
  }
}
