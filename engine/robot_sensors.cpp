#include "engine/robot_sensors.hpp"

#include "robots/range_rays.hpp"

#include <LinearMath/btTransform.h>

#include <cmath>
#include <numbers>
#include <string>

namespace hybridnav::engine {

namespace {

double wrap_angle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

}  // namespace

RobotSensors::RobotSensors(const worlds::Scenario& s, worlds::RangeSensorModel range,
                           worlds::InertialSensorModel inertial)
    : range_(range), inertial_(inertial), n_(s.robots.size()), segments_(s.segments) {
  if (s.arena.walls) {
    for (const auto& w : worlds::arena_segments(s.arena)) segments_.push_back(w);
  }
  for (std::size_t i = 0; i < n_; ++i) {
    const std::string id = std::to_string(i);
    range_noise_.emplace_back(common::stream_seed(s.seed, "sensors/range/" + id));
    encoder_noise_.emplace_back(common::stream_seed(s.seed, "sensors/encoder/" + id));
    imu_noise_.emplace_back(common::stream_seed(s.seed, "sensors/imu/" + id));
    wheel_radius_m_.push_back(s.robots[i].body.wheel_radius_m);
    axle_length_m_.push_back(s.robots[i].body.axle_length_m);
  }
  distances_.assign(worlds::kRangeSensorCount * n_, worlds::kNoRangeReading);
  last_wheel_angle_.assign(2 * n_, 0.0);
  last_velocity_.assign(3 * n_, 0.0);
  encoders_.assign(2 * n_, 0);
  count_sum_.assign(2 * n_, 0.0);
  accelerations_.assign(3 * n_, 0.0);
  gyros_.assign(3 * n_, 0.0);
  magnetic_.assign(3 * n_, 0.0);
  orientations_.assign(n_, 0.0);
}

void RobotSensors::write_imu(std::size_t i, const Vec3& a, const Vec3& w, const Vec3& b, double yaw) {
  common::GaussianStream& g = imu_noise_[i];
  const auto& m = inertial_;
  accelerations_[i] = g.normal(a.x, m.accelerometer_sigma_mps2[0]);
  accelerations_[n_ + i] = g.normal(a.y, m.accelerometer_sigma_mps2[1]);
  accelerations_[2 * n_ + i] = g.normal(a.z, m.accelerometer_sigma_mps2[2]);
  gyros_[i] = g.normal(w.x, m.gyro_sigma_radps[0]);
  gyros_[n_ + i] = g.normal(w.y, m.gyro_sigma_radps[1]);
  gyros_[2 * n_ + i] = g.normal(w.z, m.gyro_sigma_radps[2]);
  magnetic_[i] = g.normal(b.x, m.magnetometer_sigma_uT[0]);
  magnetic_[n_ + i] = g.normal(b.y, m.magnetometer_sigma_uT[1]);
  magnetic_[2 * n_ + i] = g.normal(b.z, m.magnetometer_sigma_uT[2]);
  const double deg = g.normal(yaw * (180.0 / std::numbers::pi), m.orientation_sigma_deg);
  double o = std::fmod(deg, 360.0);
  if (o < 0) o += 360.0;
  orientations_[i] = o < 360.0 ? o : 0.0;  // as numpy's mod: [0, 360)
}

void RobotSensors::count_wheels(std::size_t i, double left, double right) {
  const auto& m = inertial_;
  const double per_rad = m.encoder_counts_per_revolution * m.motor_gear_ratio / (2 * std::numbers::pi);
  const double angle[2] = {left, right};
  for (std::size_t w = 0; w < 2; ++w) {
    const double counts = (angle[w] - last_wheel_angle_[2 * i + w]) * per_rad;
    last_wheel_angle_[2 * i + w] = angle[w];
    const double sigma = m.encoder_noise_counts * std::sqrt(std::max(std::abs(counts), 1.0));
    // rps rounds each tick's increment (a drift of up to half a count per tick); here the counter
    // keeps the fraction, so the reading is the rotation plus rps's per-tick noise, rounded.
    count_sum_[w * n_ + i] += encoder_noise_[i].normal(counts, sigma);
    encoders_[w * n_ + i] = static_cast<std::int64_t>(std::nearbyint(count_sum_[w * n_ + i]));
  }
}

// ---- physics ------------------------------------------------------------------------------------

namespace {

struct ImuState {
  btVector3 velocity;  // of the IMU point, world frame
  btVector3 omega;     // world frame
  btMatrix3x3 basis;   // body to world
  double yaw;
};

ImuState imu_state(const robots::DiffDriveRobot& robot, const worlds::InertialSensorModel& m) {
  const robots::DiffDriveRobot::BodyMotion b = robot.body_motion();
  const btVector3 arm = b.frame.getBasis() * btVector3(m.imu_x_m, m.imu_y_m, 0.0);
  const btVector3 forward = b.frame.getBasis().getColumn(0);
  return {b.origin_velocity + b.angular_velocity.cross(arm), b.angular_velocity, b.frame.getBasis(),
          std::atan2(forward.y(), forward.x())};
}

}  // namespace

void RobotSensors::start(const robots::PhysicsWorld& world) {
  for (std::size_t i = 0; i < n_; ++i) {
    const robots::DiffDriveRobot& r = world.robot(i);
    last_wheel_angle_[2 * i] = r.wheel_angle_rad(0);
    last_wheel_angle_[2 * i + 1] = r.wheel_angle_rad(1);
    const ImuState s = imu_state(r, inertial_);
    for (int k = 0; k < 3; ++k) last_velocity_[3 * i + k] = s.velocity[k];
  }
  update(world, 0.0);
  std::fill(encoders_.begin(), encoders_.end(), 0);  // the counts start at 0, without noise
  std::fill(count_sum_.begin(), count_sum_.end(), 0.0);
}

void RobotSensors::update(const robots::PhysicsWorld& world, double period_s) {
  distances_fresh_ = false;
  const auto& m = inertial_;
  for (std::size_t i = 0; i < n_; ++i) {
    const robots::DiffDriveRobot& r = world.robot(i);
    count_wheels(i, r.wheel_angle_rad(0), r.wheel_angle_rad(1));
    const ImuState s = imu_state(r, m);
    btVector3 accel(0, 0, -m.gravity_mps2);
    const btVector3 before(last_velocity_[3 * i], last_velocity_[3 * i + 1], last_velocity_[3 * i + 2]);
    if (period_s > 0) accel += (s.velocity - before) / period_s;
    for (int k = 0; k < 3; ++k) last_velocity_[3 * i + k] = s.velocity[k];
    const btMatrix3x3 to_body = s.basis.transpose();
    const btVector3 a = to_body * accel;
    const btVector3 w = to_body * s.omega;
    const btVector3 b = to_body * btVector3(m.magnetometer_xy_uT, 0.0, m.magnetometer_z_uT);
    write_imu(i, {a.x(), a.y(), a.z()}, {w.x(), w.y(), w.z()}, {b.x(), b.y(), b.z()}, s.yaw);
  }
}

std::span<const double> RobotSensors::distances(const robots::PhysicsWorld& world) {
  if (distances_fresh_) return distances_;
  for (std::size_t i = 0; i < n_; ++i) {
    const robots::DiffDriveRobot& r = world.robot(i);
    const worlds::Pose2 p = r.pose();
    const double z = robots::range_sensor_height_m(r.params());
    for (std::size_t j = 0; j < worlds::kRangeSensorCount; ++j) {
      const worlds::RangeRay ray = worlds::range_ray(range_, p.x_m, p.y_m, p.theta_rad, j);
      const double d = robots::ray_distance(world, i, ray.x_m, ray.y_m, z, ray.dx, ray.dy, range_.range_m);
      common::GaussianStream& g = range_noise_[i];
      distances_[j * n_ + i] = worlds::noisy_range(
          range_, d, [&] { return 1.0 - g.uniform(); }, [&] { return g.normal(); });
    }
  }
  distances_fresh_ = true;
  return distances_;
}

// ---- kinematic ----------------------------------------------------------------------------------

void RobotSensors::start(std::span<const double> axle_poses) {
  poses_.assign(axle_poses.begin(), axle_poses.end());
  std::fill(last_wheel_angle_.begin(), last_wheel_angle_.end(), 0.0);
  std::fill(last_velocity_.begin(), last_velocity_.end(), 0.0);
  update(axle_poses, 0.0);
  std::fill(encoders_.begin(), encoders_.end(), 0);
  std::fill(count_sum_.begin(), count_sum_.end(), 0.0);
}

void RobotSensors::update(std::span<const double> axle_poses, double period_s) {
  distances_fresh_ = false;
  const auto& m = inertial_;
  for (std::size_t i = 0; i < n_; ++i) {
    const double x0 = poses_[3 * i], y0 = poses_[3 * i + 1], th0 = poses_[3 * i + 2];
    const double x1 = axle_poses[3 * i], y1 = axle_poses[3 * i + 1], th1 = axle_poses[3 * i + 2];
    // The motion between the ticks as a unicycle: the advance along the mean heading, the turn.
    const double dth = wrap_angle(th1 - th0);
    const double mid = th0 + 0.5 * dth;
    const double ds = (x1 - x0) * std::cos(mid) + (y1 - y0) * std::sin(mid);
    const double half = 0.5 * axle_length_m_[i] * dth;
    count_wheels(i, last_wheel_angle_[2 * i] + (ds - half) / wheel_radius_m_[i],
                 last_wheel_angle_[2 * i + 1] + (ds + half) / wheel_radius_m_[i]);
    // rps's IMU from (v, w) and their change over the tick.
    const double v = period_s > 0 ? ds / period_s : 0.0;
    const double w = period_s > 0 ? dth / period_s : 0.0;
    const double dv = period_s > 0 ? (v - last_velocity_[3 * i]) / period_s : 0.0;
    const double dw = period_s > 0 ? (w - last_velocity_[3 * i + 1]) / period_s : 0.0;
    last_velocity_[3 * i] = v;
    last_velocity_[3 * i + 1] = w;
    const Vec3 a{dv - dw * m.imu_y_m - w * w * m.imu_x_m, dw * m.imu_x_m - w * w * m.imu_y_m, -m.gravity_mps2};
    const Vec3 b{m.magnetometer_xy_uT * std::cos(th1), -m.magnetometer_xy_uT * std::sin(th1), m.magnetometer_z_uT};
    write_imu(i, a, {0.0, 0.0, w}, b, th1);
  }
  poses_.assign(axle_poses.begin(), axle_poses.end());
}

std::span<const double> RobotSensors::distances() {
  if (distances_fresh_) return distances_;
  std::vector<double> truth(distances_.size());
  worlds::range_geometry(range_, poses_, segments_, truth);
  for (std::size_t i = 0; i < n_; ++i) {
    common::GaussianStream& g = range_noise_[i];
    for (std::size_t j = 0; j < worlds::kRangeSensorCount; ++j) {
      distances_[j * n_ + i] = worlds::noisy_range(
          range_, truth[j * n_ + i], [&] { return 1.0 - g.uniform(); }, [&] { return g.normal(); });
    }
  }
  distances_fresh_ = true;
  return distances_;
}

}  // namespace hybridnav::engine
