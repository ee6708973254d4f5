#include "worlds/robotarium_sensors.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace hybridnav::worlds {

RangeRay range_ray(const RangeSensorModel& m, double x, double y, double theta, std::size_t j) {
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  const double px = x + m.center_offset_m * c;
  const double py = y + m.center_offset_m * s;
  const RangeSensorMount& k = m.mounts.at(j);
  return {c * k.x_m + -s * k.y_m + px, s * k.x_m + c * k.y_m + py, std::cos(theta + k.yaw_rad),
          std::sin(theta + k.yaw_rad)};
}

void range_geometry(const RangeSensorModel& m, std::span<const double> poses, std::span<const WallSegment> segments,
                    std::span<double> out) {
  if (poses.size() % 3 != 0) throw std::invalid_argument("poses: 3 values (x, y, theta) per robot");
  const std::size_t n = poses.size() / 3;
  if (out.size() != kRangeSensorCount * n) {
    throw std::invalid_argument("range_geometry: the output needs " + std::to_string(kRangeSensorCount * n) +
                                " values");
  }
  // The poses moved forward by the centre offset (rps: poses[:2] += offset * [cos, sin]).
  std::vector<double> cx(n), cy(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double th = poses[3 * i + 2];
    cx[i] = poses[3 * i] + m.center_offset_m * std::cos(th);
    cy[i] = poses[3 * i + 1] + m.center_offset_m * std::sin(th);
  }
  const double radius = m.robot_diameter_m / 2;
  for (std::size_t i = 0; i < n; ++i) {
    const double th = poses[3 * i + 2];
    const double c = std::cos(th);
    const double s = std::sin(th);
    for (std::size_t j = 0; j < kRangeSensorCount; ++j) {
      const RangeSensorMount& k = m.mounts[j];
      const double sx = c * k.x_m + -s * k.y_m + cx[i];
      const double sy = s * k.x_m + c * k.y_m + cy[i];
      const double ex = sx + m.range_m * std::cos(th + k.yaw_rad);
      const double ey = sy + m.range_m * std::sin(th + k.yaw_rad);
      const double rx = ex - sx;
      const double ry = ey - sy;
      double best = m.range_m;
      for (const WallSegment& w : segments) {
        const double ox = w.x1_m - w.x0_m;
        const double oy = w.y1_m - w.y0_m;
        const double r_cross_s = rx * oy - ry * ox;
        if (std::abs(r_cross_s) < 1e-10) continue;  // parallel
        const double qx = w.x0_m - sx;
        const double qy = w.y0_m - sy;
        const double t = (qx * oy - qy * ox) / r_cross_s;
        const double u = (qx * ry - qy * rx) / r_cross_s;
        if (0 <= t && t <= 1 && 0 <= u && u <= 1) {
          const double ix = sx + t * rx - sx;
          const double iy = sy + t * ry - sy;
          best = std::min(best, std::sqrt(ix * ix + iy * iy));
        }
      }
      const double len = std::sqrt(rx * rx + ry * ry);
      const double ux = rx / len;
      const double uy = ry / len;
      for (std::size_t o = 0; o < n; ++o) {
        if (o == i) continue;
        const double tx = cx[o] - sx;
        const double ty = cy[o] - sy;
        const double proj = tx * ux + ty * uy;
        if (!(0 <= proj && proj <= len)) continue;
        const double dx = sx + proj * ux - cx[o];
        const double dy = sy + proj * uy - cy[o];
        const double perp = std::sqrt(dx * dx + dy * dy);
        if (perp <= radius) {
          const double d = proj - std::sqrt(radius * radius - perp * perp);
          if (d >= 0) best = std::min(best, d);
        }
      }
      out[j * n + i] = best;
    }
  }
}

std::vector<WallSegment> arena_segments(const Arena& a) {
  return {{a.x_min_m, a.y_min_m, a.x_max_m, a.y_min_m},
          {a.x_max_m, a.y_min_m, a.x_max_m, a.y_max_m},
          {a.x_max_m, a.y_max_m, a.x_min_m, a.y_max_m},
          {a.x_min_m, a.y_max_m, a.x_min_m, a.y_min_m}};
}

}  // namespace hybridnav::worlds
