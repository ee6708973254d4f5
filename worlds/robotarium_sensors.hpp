#pragma once
// The Robotarium's sensors as rps V2.0.0 models them (ARobotarium's constants): the seven range
// sensors per robot (where they sit, how far they see, their error, dropout and outlier model, and
// the pure geometry of their rays against line segments and other robots' discs as rps computes
// it), the wheel encoders and the IMU (accelerometer, gyro, magnetometer, orientation). engine/robot_sensors.hpp
// reads them in a run (Bullet ray tests in physics mode); the Python module exposes the geometry
// so that hybridnav.robotarium can draw rps's noise from numpy itself.

#include "worlds/arena.hpp"

#include <array>
#include <cstddef>
#include <span>
#include <vector>

namespace hybridnav::worlds {

inline constexpr std::size_t kRangeSensorCount = 7;

/// One range sensor: position (x forward, y left; m) and direction (rad from body x) in the body
/// frame of the robot's pose moved forward by RangeSensorModel::center_offset_m.
struct RangeSensorMount {
  double x_m{0.0};
  double y_m{0.0};
  double yaw_rad{0.0};
};

/// The range sensors' model, with rps V2.0.0's values.
struct RangeSensorModel {
  std::array<RangeSensorMount, kRangeSensorCount> mounts{{{-0.04, 0.04, 3.141592653589793},
                                                          {0.0, 0.06, 3.141592653589793 / 2},
                                                          {0.04, 0.05, 3.141592653589793 / 4},
                                                          {0.05, 0.0, 0.0},
                                                          {0.04, -0.05, -3.141592653589793 / 4},
                                                          {0.0, -0.06, -3.141592653589793 / 2},
                                                          {-0.04, -0.04, -3.141592653589793}}};
  double center_offset_m{0.01};       ///< CENTER_OFFSET: the mounts' origin, ahead of the pose (m)
  double range_m{1.2};                ///< DISTANCE_SENSOR_RANGE (m): nothing nearer: no detection
  double error_fraction{0.03};        ///< DISTANCE_SENSOR_ERROR: sigma = this x the true distance
  double dropout_probability{0.035};  ///< DISTANCE_SENSOR_DROPOUT_PROB: a hit reads -1
  double outlier_probability{0.014};  ///< DISTANCE_SENSOR_OUTLIER_PROB: a hit reads U(0, range)
  double robot_diameter_m{0.11};      ///< ROBOT_DIAMETER: other robots as discs about their moved pose (geometry)
};

/// The encoders and the IMU, with rps V2.0.0's values (body frame: x forward, y left, z up).
struct InertialSensorModel {
  double encoder_counts_per_revolution{28.0};  ///< ENCODER_COUNTS_PER_REVOLUTION (of the motor)
  double motor_gear_ratio{100.37};             ///< MOTOR_GEAR_RATIO: motor turns per wheel turn
  /// ENCODER_NOISE_STD: each tick's count increment c gets N(0, (this sqrt(max(|c|, 1)))^2), then
  /// is rounded and summed (counts).
  double encoder_noise_counts{0.25};
  double imu_x_m{0.0594 - 0.00319};    ///< IMU_ORIENTATION[0]: the IMU ahead of the axle midpoint (m)
  double imu_y_m{0.0344628 - 0.0475};  ///< IMU_ORIENTATION[1]: to the left (m)
  std::array<double, 3> accelerometer_sigma_mps2{0.012929, 0.012127, 0.052979};  ///< ACCELEROMETER_NOISE_STDS
  std::array<double, 3> gyro_sigma_radps{0.001663, 0.001216, 0.002372};          ///< GYRO_NOISE_STDS
  std::array<double, 3> magnetometer_sigma_uT{3.275843, 2.365798, 5.232685};     ///< MAGNETOMETER_NOISE_STDS
  double magnetometer_xy_uT{6.0712};       ///< MAGNETOMETER_XY_AVG: the field's horizontal part, along world +x
  double magnetometer_z_uT{-39.8594};      ///< MAGNETOMETER_Z_AVG
  double orientation_sigma_deg{0.310830};  ///< ORIENTATION_NOISE_STD (degrees)
  /// rps's accelerometer reads the acceleration plus (0, 0, -gravity): -9.81 m/s^2 on z at rest.
  double gravity_mps2{9.81};
};

/// A reading that saw nothing (and a dropout), as rps writes it.
inline constexpr double kNoRangeReading = -1.0;

/// The start and unit direction of sensor j of a robot at pose (x, y, theta) (world frame, m, rad).
struct RangeRay {
  double x_m, y_m, dx, dy;
};
RangeRay range_ray(const RangeSensorModel& model, double x_m, double y_m, double theta_rad, std::size_t sensor);

/// rps's geometry before its noise: for every robot i (poses: x, y, theta per robot, m, rad) and
/// sensor j, the distance (m) along the ray to the nearest segment or other robot's disc (of
/// robot_diameter_m about its pose moved center_offset_m ahead), range_m when nothing is nearer.
/// Written to out[j * N + i] (rps's 7 x N array, row-major). Same formulas, in the same order, as
/// rps.utilities.sensors.simulate_distance_sensors. Throws std::invalid_argument for wrong sizes.
void range_geometry(const RangeSensorModel& model, std::span<const double> poses, std::span<const WallSegment> segments,
                    std::span<double> out);

/// The arena's four sides as segments (x_min to x_max at y_min, ...): the walls' inner faces.
std::vector<WallSegment> arena_segments(const Arena& arena);

/// rps's mixture for one sensor whose true distance is true_m (range_m or more: no hit, -1, and
/// nothing is drawn): uniform() < dropout: -1; else uniform() < outlier: range_m uniform(); else
/// true_m (1 + error normal()) clipped to [0, range_m]. uniform() in [0, 1), normal() N(0, 1).
template <class Uniform, class Normal>
double noisy_range(const RangeSensorModel& model, double true_m, Uniform&& uniform, Normal&& normal) {
  if (!(true_m < model.range_m)) return kNoRangeReading;
  if (uniform() < model.dropout_probability) return kNoRangeReading;
  if (uniform() < model.outlier_probability) return model.range_m * uniform();
  const double v = true_m + model.error_fraction * true_m * normal();
  return v < 0.0 ? 0.0 : v > model.range_m ? model.range_m : v;
}

}  // namespace hybridnav::worlds
