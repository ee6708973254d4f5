#pragma once
// The physical world a scenario describes: arena walls, obstacle bodies, ground friction.
// Plain data, filled by the scenario loader; engine/ builds the Bullet world from it.

#include <cmath>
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

/// A line-segment obstacle as the Robotarium gives them (its M x 2 x 2 `obstacles`): a thin wall
/// from (x0, y0) to (x1, y1) (world frame, m). The physics world makes it a box of the segment's
/// length, thickness_m across and height_m tall, centred on the segment; the range sensors see it.
struct WallSegment {
  double x0_m{0.0};
  double y0_m{0.0};
  double x1_m{0.0};
  double y1_m{0.0};
  double thickness_m{0.01};  ///< across the segment (m); its faces lie thickness_m / 2 off the line
  double height_m{0.1};      ///< extrusion height (m)
};

/// The body of a wall segment: a Box centred on its midpoint, size (length, thickness), yawed along it.
inline ObstacleGeometry segment_geometry(const WallSegment& w) {
  ObstacleGeometry g;
  g.kind = ObstacleGeometry::Kind::Box;
  g.center_x_m = 0.5 * (w.x0_m + w.x1_m);
  g.center_y_m = 0.5 * (w.y0_m + w.y1_m);
  g.size_x_m = std::hypot(w.x1_m - w.x0_m, w.y1_m - w.y0_m);
  g.size_y_m = w.thickness_m;
  g.yaw_rad = std::atan2(w.y1_m - w.y0_m, w.x1_m - w.x0_m);
  g.height_m = w.height_m;
  return g;
}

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
