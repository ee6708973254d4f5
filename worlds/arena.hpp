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

/// Ground contact: the wheel-ground friction coefficient and optional low-friction patches.
struct Ground {
  double wheel_friction{1.0};  ///< Coulomb coefficient between drive wheels and the ground
  std::vector<FrictionPatch> patches;
};

}  // namespace hybridnav::worlds
