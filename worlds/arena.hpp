#pragma once
// The physical world a scenario describes: arena walls, obstacle bodies, ground friction.
// Plain data, filled by the scenario loader; engine/ builds the Bullet world from it.

#include <string>
#include <vector>

namespace hybridnav::worlds {

/// A planar pose in the world frame (metres, radians; theta counter-clockwise from +x).
struct Pose2 {
  double x_m{0.0};
  double y_m{0.0};
  double theta_rad{0.0};
};

/// The rectangular arena; walls are static boxes just outside these bounds (world frame, m).
struct Arena {
  double x_min_m{-1.6};
  double x_max_m{1.6};
  double y_min_m{-1.0};
  double y_max_m{1.0};
  double wall_height_m{0.1};
  double wall_thickness_m{0.05};
  bool walls{true};  ///< whether the physics world gets wall bodies
};

/// Physical shape of an obstacle in the physics world (world frame, m, rad). None: the obstacle
/// exists only for the controller (e.g. a virtual workspace bound).
struct ObstacleGeometry {
  enum class Kind { None, Box, Disc, Ellipse };
  Kind kind{Kind::None};
  double center_x_m{0.0};
  double center_y_m{0.0};
  double size_x_m{0.0};    ///< Box: full extent along its own x
  double size_y_m{0.0};    ///< Box: full extent along its own y
  double radius_m{0.0};    ///< Disc: radius
  double radius_x_m{0.0};  ///< Ellipse: semi-axis along its own x
  double radius_y_m{0.0};  ///< Ellipse: semi-axis along its own y
  double yaw_rad{0.0};     ///< Box, Ellipse: rotation about z
  double height_m{0.1};    ///< extrusion height
};

/// A rectangle of the ground with its own wheel friction coefficient (world frame, m).
struct FrictionPatch {
  double x_min_m{0.0};
  double x_max_m{0.0};
  double y_min_m{0.0};
  double y_max_m{0.0};
  double wheel_friction{0.1};
};

/// How the drive wheels exert traction on the ground (docs/physics.md, "Wheel-ground contact").
enum class WheelContactModel {
  Coulomb,  ///< Bullet's rigid contact friction: no slip below the Coulomb limit mu N
  Creep,    ///< frictionless Bullet contact plus a brush-model traction force from the slip speed
};

/// Ground contact: the wheel-ground friction coefficient, the contact model and optional
/// low-friction patches.
struct Ground {
  double wheel_friction{1.0};  ///< Coulomb coefficient between drive wheels and the ground
  WheelContactModel contact_model{WheelContactModel::Creep};
  /// Creep model: per-wheel slip stiffness C, the traction force per unit slip speed at small
  /// slip (N per m/s); F = mu N (1 - (1 - min(1, C s / (3 mu N)))^3) along -slip.
  double slip_stiffness_N_per_mps{5.0};
  std::vector<FrictionPatch> patches;
};

}  // namespace hybridnav::worlds
