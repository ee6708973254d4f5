#pragma once
// The Robotarium's sensors in a run, with rps V2.0.0's figures (worlds/robotarium_sensors.hpp):
// seven range sensors per robot, the wheel encoders, the accelerometer, gyro, magnetometer and
// orientation. Physics mode reads the Bullet world: ray tests against the other robots, the walls,
// the obstacle bodies and the segments; the encoders count the wheels' real rotation; the IMU
// reads the chassis' rigid-body motion. Kinematic mode reads the motion between ticks and the
// segments, walls and other robots by rps's geometry. Every reading's noise comes from the run's
// own streams ("sensors/range/i", "sensors/encoder/i", "sensors/imu/i"), so sensors never change
// any other stream and a run replays bit for bit. Layouts are rps's, row-major: 7 x N, 2 x N, 3 x N, N.

#include "common/random_streams.hpp"
#include "robots/physics_world.hpp"
#include "worlds/robotarium_sensors.hpp"
#include "worlds/scenario.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace hybridnav::engine {

/// The readings of one run's sensors at its current tick.
class RobotSensors {
 public:
  RobotSensors(const worlds::Scenario& scenario, worlds::RangeSensorModel range = {},
               worlds::InertialSensorModel inertial = {});

  /// Physics: the readings at t = 0 (encoders 0, the robots at rest as built).
  void start(const robots::PhysicsWorld& world);
  /// Physics: the readings after one more control tick of period_s (s).
  void update(const robots::PhysicsWorld& world, double period_s);
  /// Kinematic: the same from the axle poses (x, y, theta per robot; m, rad) of each tick.
  void start(std::span<const double> axle_poses);
  void update(std::span<const double> axle_poses, double period_s);

  /// The range readings of the current tick (7 x N, m; -1: nothing seen or a dropout), drawn at
  /// the first call in a tick: physics by Bullet rays, kinematic by rps's geometry at the last poses.
  std::span<const double> distances(const robots::PhysicsWorld& world);
  std::span<const double> distances();
  /// Counts since the start, 2 x N (left row, then right): the wheel's rotation in counts plus
  /// rps's per-tick noise N(0, (0.25 sqrt(max(|c|, 1)))^2), summed, then rounded (rps rounds each
  /// tick's increment instead, which drifts by up to half a count per tick).
  std::span<const std::int64_t> encoders() const { return encoders_; }
  /// 3 x N, body frame: m/s^2 (rps: z reads -9.81 at rest), rad/s, uT.
  std::span<const double> accelerations() const { return accelerations_; }
  std::span<const double> gyros() const { return gyros_; }
  std::span<const double> magnetic_fields() const { return magnetic_; }
  /// Heading in degrees, [0, 360), one per robot.
  std::span<const double> orientations() const { return orientations_; }

  const worlds::RangeSensorModel& range_model() const { return range_; }
  const worlds::InertialSensorModel& inertial_model() const { return inertial_; }

 private:
  struct Vec3 {
    double x, y, z;
  };
  // Writes robot i's IMU readings, with their noise, from the body-frame acceleration (gravity
  // term included), angular velocity and magnetic field, and the heading.
  void write_imu(std::size_t i, const Vec3& accel_body, const Vec3& omega_body, const Vec3& field_body, double yaw_rad);
  void count_wheels(std::size_t i, double left_rad, double right_rad);

  worlds::RangeSensorModel range_;
  worlds::InertialSensorModel inertial_;
  std::size_t n_{0};
  std::vector<worlds::WallSegment> segments_;           // kinematic: the scenario's segments and the arena's sides
  std::vector<double> wheel_radius_m_, axle_length_m_;  // kinematic: the wheels from the motion
  std::vector<common::GaussianStream> range_noise_, encoder_noise_, imu_noise_;
  std::vector<double> distances_;
  bool distances_fresh_{false};
  std::vector<double> poses_;             // kinematic: the last axle poses
  std::vector<double> last_wheel_angle_;  // 2 per robot (rad)
  std::vector<double> last_velocity_;     // physics: the IMU point's world velocity; kinematic: v, w
  std::vector<double> count_sum_;         // the counts with their noise, unrounded
  std::vector<std::int64_t> encoders_;
  std::vector<double> accelerations_, gyros_, magnetic_, orientations_;
};

}  // namespace hybridnav::engine
