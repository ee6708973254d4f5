#pragma once
// Signed 2D distances between a robot's chassis circle and the physical shapes of a world
// (discs, boxes, ellipses), used by the scenario loader's placement checks and by the physics
// world's distance monitor. World frame, metres.

#include "worlds/arena.hpp"

namespace hybridnav::worlds {

/// Signed distance between two circles (centres a, b; radii ar, br): negative when they overlap (m).
[[nodiscard]] double circle_circle_distance(double ax, double ay, double ar, double bx, double by, double br);

/// Signed distance between a chassis circle (centre cx, cy; radius r) and a shape (m).
/// Ellipse: exact point-to-ellipse distance (Newton on Eberly's root function), minus r; exact
/// for separated bodies, the centre's depth minus r when overlapping. None: +infinity.
[[nodiscard]] double circle_obstacle_distance(double cx, double cy, double r, const ObstacleGeometry& g);

}  // namespace hybridnav::worlds
