#pragma once
// A 2-D point or vector of doubles: world coordinates (m, x right / y up) or pixel coordinates
// (px, x right / y down from the image's top-left corner), depending on where it is used.

#include <cmath>

namespace hybridnav::render {

/// A 2-D point or vector; the unit and frame are those of the field or argument holding it.
struct Vec2 {
  double x{0.0};
  double y{0.0};

  /// Component-wise arithmetic (same unit and frame for both operands).
  friend constexpr Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
  friend constexpr Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
  friend constexpr Vec2 operator-(Vec2 a) { return {-a.x, -a.y}; }
  friend constexpr Vec2 operator*(Vec2 a, double s) { return {a.x * s, a.y * s}; }
  friend constexpr Vec2 operator*(double s, Vec2 a) { return {a.x * s, a.y * s}; }
  friend constexpr bool operator==(Vec2 a, Vec2 b) = default;
};

/// Dot product a . b (units of a times units of b).
constexpr double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
/// z component of the cross product a x b (units of a times units of b).
constexpr double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
/// Euclidean length of v (units of v).
inline double length(Vec2 v) { return std::hypot(v.x, v.y); }
/// Unit vector along angle_rad measured counter-clockwise from +x in a y-up frame.
inline Vec2 unit_vector(double angle_rad) { return {std::cos(angle_rad), std::sin(angle_rad)}; }
/// v rotated by angle_rad, counter-clockwise in a y-up frame (clockwise on a y-down screen).
inline Vec2 rotated(Vec2 v, double angle_rad) {
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}

}  // namespace hybridnav::render
