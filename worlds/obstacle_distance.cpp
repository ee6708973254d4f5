#include "worlds/obstacle_distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace hybridnav::worlds {
namespace {

using Kind = ObstacleGeometry::Kind;

double robust_length(double a, double b) { return std::hypot(a, b); }

// Eberly, "Distance from a Point to an Ellipse, an Ellipsoid, or a Hyperellipsoid": root of
// F(s) = (r0 z0 / (s + r0))^2 + (z1 / (s + 1))^2 - 1 by bisection (exact to the last bit).
double ellipse_root(double r0, double z0, double z1, double g) {
  const double n0 = r0 * z0;
  double s0 = z1 - 1.0;
  double s1 = g < 0.0 ? 0.0 : robust_length(n0, z1) - 1.0;
  double s = 0.0;
  for (int i = 0; i < 2200; ++i) {
    s = 0.5 * (s0 + s1);
    if (s == s0 || s == s1) break;
    const double ratio0 = n0 / (s + r0);
    const double ratio1 = z1 / (s + 1.0);
    const double value = ratio0 * ratio0 + ratio1 * ratio1 - 1.0;
    if (value > 0.0) {
      s0 = s;
    } else if (value < 0.0) {
      s1 = s;
    } else {
      break;
    }
  }
  return s;
}

// Unsigned distance from (y0, y1), y0, y1 >= 0, to the ellipse with semi-axes e0 >= e1 > 0.
double point_ellipse_distance_quadrant(double e0, double e1, double y0, double y1) {
  if (y1 > 0.0) {
    if (y0 > 0.0) {
      const double z0 = y0 / e0;
      const double z1 = y1 / e1;
      const double g = z0 * z0 + z1 * z1 - 1.0;
      if (g == 0.0) return 0.0;
      const double r0 = (e0 / e1) * (e0 / e1);
      const double sbar = ellipse_root(r0, z0, z1, g);
      const double x0 = r0 * y0 / (sbar + r0);
      const double x1 = y1 / (sbar + 1.0);
      return std::hypot(x0 - y0, x1 - y1);
    }
    return std::abs(y1 - e1);
  }
  const double numer0 = e0 * y0;
  const double denom0 = e0 * e0 - e1 * e1;
  if (numer0 < denom0) {
    const double xde0 = numer0 / denom0;
    const double x0 = e0 * xde0;
    const double x1 = e1 * std::sqrt(std::max(0.0, 1.0 - xde0 * xde0));
    return std::hypot(x0 - y0, x1);
  }
  return std::abs(y0 - e0);
}

// Signed distance from a point (ellipse frame) to the ellipse boundary: negative inside.
double point_ellipse_signed_distance(double rx, double ry, double px, double py) {
  double e0 = rx;
  double e1 = ry;
  double y0 = std::abs(px);
  double y1 = std::abs(py);
  if (e1 > e0) {
    std::swap(e0, e1);
    std::swap(y0, y1);
  }
  const double d = point_ellipse_distance_quadrant(e0, e1, y0, y1);
  const double inside = (y0 / e0) * (y0 / e0) + (y1 / e1) * (y1 / e1) - 1.0;
  return inside < 0.0 ? -d : d;
}

void to_local(const ObstacleGeometry& g, double x, double y, double& lx, double& ly) {
  const double dx = x - g.center_x_m;
  const double dy = y - g.center_y_m;
  const double c = std::cos(g.yaw_rad);
  const double s = std::sin(g.yaw_rad);
  lx = c * dx + s * dy;
  ly = -s * dx + c * dy;
}

}  // namespace

double circle_circle_distance(double ax, double ay, double ar, double bx, double by, double br) {
  return std::hypot(ax - bx, ay - by) - ar - br;
}

double circle_obstacle_distance(double cx, double cy, double r, const ObstacleGeometry& g) {
  switch (g.kind) {
    case Kind::None:
      return std::numeric_limits<double>::infinity();
    case Kind::Disc:
      return circle_circle_distance(cx, cy, r, g.center_x_m, g.center_y_m, g.radius_m);
    case Kind::Box: {
      double lx = 0.0;
      double ly = 0.0;
      to_local(g, cx, cy, lx, ly);
      const double qx = std::abs(lx) - 0.5 * g.size_x_m;
      const double qy = std::abs(ly) - 0.5 * g.size_y_m;
      const double outside = std::hypot(std::max(qx, 0.0), std::max(qy, 0.0));
      const double inside = std::min(std::max(qx, qy), 0.0);
      return outside + inside - r;
    }
    case Kind::Ellipse: {
      double lx = 0.0;
      double ly = 0.0;
      to_local(g, cx, cy, lx, ly);
      return point_ellipse_signed_distance(g.radius_x_m, g.radius_y_m, lx, ly) - r;
    }
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace hybridnav::worlds
