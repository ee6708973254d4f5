// The Robotarium's sensors in a run (engine/robot_sensors.hpp): range rays hit walls, segments and
// robots at the geometric distance, the noise model's rates are the configured ones, encoders
// count the wheels' rotation, the IMU at rest reads gravity and no rotation; and a scenario
// driven from outside (controller.type external) needs no target set.

#include "engine/controller_setup.hpp"
#include "engine/robot_sensors.hpp"
#include "engine/simulation.hpp"
#include "worlds/robotarium_sensors.hpp"
#include "worlds/scenario_loader.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <string>

using namespace hybridnav;

namespace {

// Two robots (axle poses given), one wall segment at x = 0.8 from y = -0.5 to 0.5; driven from outside.
worlds::Scenario sensor_scenario(const std::string& robots, const std::string& extra = "") {
  const std::string text = "version: 1\ncontroller: {type: external}\ntiming: {duration_s: 5}\nrobots:\n" + robots +
                           "segments:\n  - {from_m: [0.8, -0.5], to_m: [0.8, 0.5], thickness_m: 0.01}\n" + extra;
  return worlds::load_scenario_text(text, "<test>");
}

worlds::RangeSensorModel noiseless_range() {
  worlds::RangeSensorModel m;
  m.error_fraction = 0.0;
  m.dropout_probability = 0.0;
  m.outlier_probability = 0.0;
  return m;
}

worlds::InertialSensorModel noiseless_inertial() {
  worlds::InertialSensorModel m;
  m.encoder_noise_counts = 0.0;
  m.accelerometer_sigma_mps2 = {0, 0, 0};
  m.gyro_sigma_radps = {0, 0, 0};
  m.magnetometer_sigma_uT = {0, 0, 0};
  m.orientation_sigma_deg = 0.0;
  return m;
}

// Robot 1's axle at (0, 0) facing the segment; robot 2's axle at (0, 0.6) facing +x.
const char* kTwoRobots =
    "  - {x_m: 0.01, y_m: 0.0, theta_rad: 0, lookahead_m: 0.01}\n"
    "  - {x_m: 0.01, y_m: 0.6, theta_rad: 0, lookahead_m: 0.01}\n";

}  // namespace

TEST_CASE("rps's range geometry: a segment ahead and a robot's disc", "[sensors]") {
  const worlds::RangeSensorModel m;
  // Robot 0 at the origin facing +x, robot 1 at (0.5, 0) facing -x; a segment at x = 0.3 only
  // covers y >= 0.2, so robot 0's forward ray meets robot 1's disc.
  const std::vector<double> poses = {0.0, 0.0, 0.0, 0.5, 0.0, std::numbers::pi};
  const std::vector<worlds::WallSegment> segments = {{0.3, 0.2, 0.3, 1.0}};
  std::vector<double> out(7 * 2);
  worlds::range_geometry(m, poses, segments, out);
  // Sensor 3 looks ahead from 0.05 m before the pose moved by the 0.01 m offset: x = 0.06.
  // Robot 1's disc (radius 0.055) is centred at 0.5 - 0.01 = 0.49: its near side at 0.435.
  CHECK(out[3 * 2 + 0] == Approx(0.435 - 0.06).margin(1e-12));
  CHECK(out[3 * 2 + 1] == Approx(0.435 - 0.06).margin(1e-12));  // and robot 1 sees robot 0 alike
  // Sensor 2 (45 degrees left) of robot 0 starts at (0.05, 0.05) and meets x = 0.3 at y = 0.3.
  CHECK(out[2 * 2 + 0] == Approx(0.25 * std::sqrt(2.0)).margin(1e-12));
  // Sensor 0 looks back: nothing behind robot 0.
  CHECK(out[0 * 2 + 0] == m.range_m);
  // A reading beyond the range sees nothing, and the mixture is -1 there without any draw.
  int draws = 0;
  const double r = worlds::noisy_range(
      m, m.range_m,
      [&] {
        ++draws;
        return 0.5;
      },
      [&] {
        ++draws;
        return 0.0;
      });
  CHECK(r == worlds::kNoRangeReading);
  CHECK(draws == 0);
}

TEST_CASE("physics range rays hit a segment and another robot at the geometric distance", "[sensors][physics]") {
  const worlds::Scenario s = sensor_scenario(kTwoRobots);
  engine::RunSession session(s, engine::build_controller(s));
  engine::RobotSensors sensors(s, noiseless_range(), noiseless_inertial());
  const robots::PhysicsWorld& world = session.simulation().run().world();
  sensors.start(world);
  const auto d = sensors.distances(world);
  // Robot 1's forward sensor at x = 0.06 faces the wall's near face at 0.8 - 0.005.
  CHECK(d[3 * 2 + 0] == Approx(0.795 - 0.06).margin(1e-4));
  // Robot 1's left sensor (0, 0.06) + 0.01 offset looks at robot 2's chassis (radius 0.055 about
  // its axle at y = 0.6): 0.6 - 0.055 - 0.06 = 0.485 (the disc of rps's geometry is centred
  // 0.01 m ahead, where the ray passes 0.01 m off its centre: 0.6 - sqrt(0.055^2 - 0.01^2) - 0.06).
  CHECK(d[1 * 2 + 0] == Approx(0.485).margin(1e-3));
  std::vector<double> truth(14);
  const std::vector<double> poses = {0.0, 0.0, 0.0, 0.0, 0.6, 0.0};
  worlds::range_geometry(worlds::RangeSensorModel{}, poses, s.segments, truth);
  CHECK(d[1 * 2 + 0] == Approx(truth[1 * 2 + 0]).margin(2e-3));
  CHECK(truth[3 * 2 + 0] == Approx(0.8 - 0.06).margin(1e-12));  // rps: the segment's line itself
  // Robot 1's right sensor sees the arena's wall at y = -1 (walls are bodies; rps has none).
  CHECK(d[5 * 2 + 0] == Approx(1.0 - 0.06).margin(1e-4));
  // Robot 2 looks ahead past the segment's end (y = 0.5): the arena wall 1.54 m away is beyond
  // the 1.2 m range, no detection; its left sensor sees the wall at y = 1.
  CHECK(d[3 * 2 + 1] == worlds::kNoRangeReading);
  CHECK(d[1 * 2 + 1] == Approx(1.0 - 0.6 - 0.06).margin(1e-4));
}

TEST_CASE("range dropouts and outliers come at the configured rates", "[sensors]") {
  worlds::RangeSensorModel m;
  common::GaussianStream g(common::stream_seed(7, "test/range"));
  const int n = 40000;
  int dropouts = 0, outliers = 0, noisy = 0;
  double sum = 0.0, sum2 = 0.0;
  const double truth = 0.5;
  for (int k = 0; k < n; ++k) {
    const double r = worlds::noisy_range(
        m, truth, [&] { return 1.0 - g.uniform(); }, [&] { return g.normal(); });
    if (r == worlds::kNoRangeReading) {
      ++dropouts;
    } else if (std::abs(r - truth) > 6 * m.error_fraction * truth) {
      ++outliers;  // an outlier this far off (a noisy reading is within 6 sigma)
    } else {
      ++noisy;
      sum += r;
      sum2 += r * r;
    }
  }
  const double p_drop = static_cast<double>(dropouts) / n;
  CHECK(std::abs(p_drop - m.dropout_probability) <
        4 * std::sqrt(m.dropout_probability * (1 - m.dropout_probability) / n));
  // Outliers are U(0, 1.2): the share farther than 6 sigma (0.09 m) from the truth is 1 - 0.18 / 1.2.
  const double p_out =
      static_cast<double>(outliers) / (n - dropouts) / (1 - 2 * 6 * m.error_fraction * truth / m.range_m);
  CHECK(std::abs(p_out - m.outlier_probability) < 4 * std::sqrt(m.outlier_probability / (n - dropouts)));
  const double mean = sum / noisy;
  const double sd = std::sqrt(sum2 / noisy - mean * mean);
  CHECK(mean == Approx(truth).margin(1e-3));
  CHECK(sd == Approx(m.error_fraction * truth).epsilon(0.05));
}

TEST_CASE("encoders count the wheels' rotation; the IMU at rest reads gravity", "[sensors][physics]") {
  const worlds::Scenario s = sensor_scenario(kTwoRobots);
  engine::RunSession session(s, engine::build_controller(s));
  engine::RobotSensors sensors(s, noiseless_range(), noiseless_inertial());
  const robots::PhysicsWorld& world = session.simulation().run().world();
  sensors.start(world);
  // At rest: gravity on z (rps's sign), no rotation, rps's magnetic field at heading 0.
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(sensors.accelerations()[i] == Approx(0.0).margin(1e-6));
    CHECK(sensors.accelerations()[4 + i] == Approx(-9.81).margin(1e-6));
    for (int k = 0; k < 3; ++k) CHECK(sensors.gyros()[k * 2 + i] == Approx(0.0).margin(1e-6));
    CHECK(sensors.magnetic_fields()[i] == Approx(6.0712).margin(1e-6));
    CHECK(sensors.magnetic_fields()[4 + i] == Approx(-39.8594).margin(1e-6));
    CHECK(sensors.encoders()[i] == 0);
  }
  // Robot 1 drives straight at 6.25 rad/s per wheel, robot 2 turns in place; stand still after.
  const double period = s.timing.control_period_s;
  const double per_rad = 28.0 * 100.37 / (2 * std::numbers::pi);
  const std::vector<controller::WheelSpeeds> drive = {{6.25, 6.25}, {-3.0, 3.0}};
  for (int k = 0; k < 30; ++k) {
    session.step(drive);
    sensors.update(world, period);
    for (std::size_t i = 0; i < 2; ++i) {
      for (int w = 0; w < 2; ++w) {
        const double counts = world.robot(i).wheel_angle_rad(w) * per_rad;
        CHECK(std::abs(static_cast<double>(sensors.encoders()[w * 2 + i]) - counts) <= 0.5);
      }
    }
  }
  CHECK(sensors.encoders()[0] == Approx(30 * period * 6.25 * per_rad).epsilon(0.01));  // ~2768 counts
  CHECK(sensors.encoders()[1] == Approx(-30 * period * 3.0 * per_rad).epsilon(0.01));
  CHECK(sensors.encoders()[3] == Approx(30 * period * 3.0 * per_rad).epsilon(0.01));
  // Turning in place at w = 2 r 3 / axle: the gyro's z reads it.
  const double w = 2 * 0.016 * 3.0 / 0.105;
  CHECK(sensors.gyros()[2 * 2 + 1] == Approx(w).epsilon(0.02));
  const std::vector<controller::WheelSpeeds> stop = {{0.0, 0.0}, {0.0, 0.0}};
  for (int k = 0; k < 30; ++k) {
    session.step(stop);
    sensors.update(world, period);
  }
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(sensors.accelerations()[4 + i] == Approx(-9.81).margin(1e-3));
    CHECK(std::abs(sensors.accelerations()[i]) < 1e-3);
    CHECK(std::abs(sensors.gyros()[2 * 2 + i]) < 1e-3);
  }
  // The heading robot 2 turned to, in degrees [0, 360), matches its pose.
  double yaw = world.robot(1).pose().theta_rad * 180.0 / std::numbers::pi;
  if (yaw < 0) yaw += 360.0;
  CHECK(sensors.orientations()[1] == Approx(yaw).margin(1e-9));
}

TEST_CASE("the session's sensors: seeded, replayed by reset, rps's noise", "[sensors][physics]") {
  const worlds::Scenario s = sensor_scenario(kTwoRobots);
  engine::RunSession session(s, engine::build_controller(s));
  const std::vector<controller::WheelSpeeds> drive = {{5.0, 5.0}, {0.0, 0.0}};
  auto record = [&] {
    std::vector<double> all;
    for (int k = 0; k < 10; ++k) {
      session.step(drive);
      const auto d = session.distances();
      all.insert(all.end(), d.begin(), d.end());
      for (auto c : session.sensors().encoders()) all.push_back(static_cast<double>(c));
      for (auto a : session.sensors().accelerations()) all.push_back(a);
    }
    return all;
  };
  const std::vector<double> first = record();
  session.reset();
  CHECK(record() == first);
  // The accelerometer's noise is rps's: z scatters by about 0.053 m/s^2 about -9.81 at rest.
  session.reset();
  double sum = 0, sum2 = 0;
  const int ticks = 100;
  for (int k = 0; k < ticks; ++k) {
    session.step(std::vector<controller::WheelSpeeds>{{0.0, 0.0}, {0.0, 0.0}});
    const double z = session.sensors().accelerations()[4 + 1];
    sum += z;
    sum2 += z * z;
  }
  const double mean = sum / ticks;
  CHECK(mean == Approx(-9.81).margin(0.02));
  CHECK(std::sqrt(sum2 / ticks - mean * mean) == Approx(0.052979).epsilon(0.3));
}

TEST_CASE("a scenario driven from outside needs no target set and gives no V verdict", "[sensors][external]") {
  const worlds::Scenario s = sensor_scenario(kTwoRobots);
  CHECK(s.patrol.empty());
  CHECK(s.formation.empty());
  REQUIRE(s.segments.size() == 1);
  engine::RunSession session(s, engine::build_controller(s));
  for (int k = 0; k < 30; ++k) session.step(std::vector<controller::WheelSpeeds>{{5.0, 5.0}, {5.0, 5.0}});
  const engine::RunSummary summary = session.summary();
  CHECK(summary.controller == controller::ControllerType::External);
  CHECK_FALSE(summary.final_V.has_value());
  CHECK_FALSE(summary.converged);
  CHECK_FALSE(summary.convergence_v_tolerance.has_value());
  REQUIRE(summary.min_pair_distance_m.has_value());
  CHECK(*summary.min_pair_distance_m == Approx(0.6).margin(0.01));
  // The built-in command of an external controller is standstill.
  engine::RunSession still(s, engine::build_controller(s));
  for (const auto& w : still.controller_wheel_speeds()) {
    CHECK(w.left_radps == 0.0);
    CHECK(w.right_radps == 0.0);
  }
  // Without controller.type external the missing target set is still an error.
  CHECK_THROWS_WITH(worlds::load_scenario_text("version: 1\nrobots:\n  - {x_m: 0, y_m: 0, theta_rad: 0}\n", "<text>"),
                    Catch::Contains("<text>:1:1: error:") && Catch::Contains("controller.type: external"));
}

TEST_CASE("segments: located errors, a body in physics, a round trip through scenario.yaml", "[sensors][scenario]") {
  const auto located = [](const std::string& seg, const std::string& what) {
    const std::string text =
        "version: 1\ncontroller: {type: external}\nrobots:\n  - {x_m: 0, y_m: 0, theta_rad: 0}\n"
        "segments:\n  - " +
        seg + "\n";
    CHECK_THROWS_WITH(worlds::load_scenario_text(text, "<text>"), Catch::Contains(what));
  };
  located("{from_m: [1, 0], to_m: [1, 0]}", "<text>:6:28: error: segments[1].to_m: the segment has no length");
  located("{from_m: [1, 0]}", "<text>:6:5: error: segments[1]: missing required key 'to_m'");
  located("{from_m: [1, 0], to_m: [1, 1], thickness_m: 0}", "segments[1].thickness_m");
  const worlds::Scenario s = sensor_scenario(kTwoRobots);
  const worlds::Scenario back = worlds::load_scenario_text(worlds::emit_scenario(s), "<emitted>");
  REQUIRE(back.segments.size() == 1);
  CHECK(back.segments[0].x0_m == 0.8);
  CHECK(back.segments[0].y1_m == 0.5);
  const robots::PhysicsWorldSettings c = engine::physics_config(s);
  REQUIRE(c.obstacles.size() == 1);
  CHECK(c.obstacles[0].name == "segment 1");
  CHECK(c.obstacles[0].geometry.size_x_m == Approx(1.0));
  // A robot placed across a segment is refused by the physics world's placement check.
  const worlds::Scenario across = sensor_scenario("  - {x_m: 0.8, y_m: 0.0, theta_rad: 0, lookahead_m: 0.01}\n");
  CHECK_THROWS_WITH(robots::validate_config(engine::physics_config(across)), Catch::Contains("segment 1"));
}

TEST_CASE("kinematic sensors read the motion between ticks by rps's formulas", "[sensors][kinematic]") {
  const worlds::Scenario s = sensor_scenario(kTwoRobots);
  engine::RobotSensors sensors(s, noiseless_range(), noiseless_inertial());
  const double T = 0.033;
  // Robot 1 drives 0.1 m/s along x; robot 2 turns in place at 1 rad/s.
  std::vector<double> poses = {0.0, 0.0, 0.0, 0.0, 0.6, 0.0};
  sensors.start(poses);
  for (int k = 1; k <= 10; ++k) {
    poses[0] = 0.1 * T * k;
    poses[5] = 1.0 * T * k;
    sensors.update(poses, T);
  }
  const double per_m = 28.0 * 100.37 / (2 * std::numbers::pi) / 0.016;
  CHECK(std::abs(static_cast<double>(sensors.encoders()[0]) - 0.1 * T * 10 * per_m) <= 0.5);
  CHECK(sensors.encoders()[0] == sensors.encoders()[2]);
  CHECK(std::abs(static_cast<double>(sensors.encoders()[3]) - 0.5 * 0.105 * T * 10 * per_m) <= 0.5);
  CHECK(sensors.encoders()[1] == -sensors.encoders()[3]);
  CHECK(sensors.gyros()[2 * 2 + 1] == Approx(1.0).epsilon(1e-9));
  // Constant (v, w): rps's accelerometer reads the centripetal term at its IMU position, and gravity.
  const worlds::InertialSensorModel m;
  CHECK(sensors.accelerations()[1] == Approx(-m.imu_x_m).epsilon(1e-9));
  CHECK(sensors.accelerations()[2 + 1] == Approx(-m.imu_y_m).epsilon(1e-9));
  CHECK(sensors.accelerations()[0] == Approx(0.0).margin(1e-9));
  CHECK(sensors.accelerations()[4] == -9.81);
  CHECK(sensors.magnetic_fields()[1] == Approx(6.0712 * std::cos(0.33)).epsilon(1e-9));
  CHECK(sensors.magnetic_fields()[2 + 1] == Approx(-6.0712 * std::sin(0.33)).epsilon(1e-9));
  CHECK(sensors.orientations()[1] == Approx(0.33 * 180 / std::numbers::pi).epsilon(1e-9));
  // The range geometry of the last poses: robot 1's front sensor to the segment at x = 0.8
  // (rps's line; the kinematic mode has no wall thickness), from 0.033 m further on.
  const auto d = sensors.distances();
  CHECK(d[3 * 2 + 0] == Approx(0.8 - 0.06 - 0.033).margin(1e-12));
}
