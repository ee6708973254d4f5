#include "render/polygon_triangulation.hpp"

#include <cmath>

namespace hybridnav::render {

double signed_area(std::span<const Vec2> polygon) {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    twice += cross(polygon[i], polygon[(i + 1) % polygon.size()]);
  }
  return 0.5 * twice;
}

namespace {

bool inside_triangle(Vec2 p, Vec2 a, Vec2 b, Vec2 c) {
  // Counter-clockwise triangle abc; points on an edge count as inside (conservative for ears).
  return cross(b - a, p - a) >= 0.0 && cross(c - b, p - b) >= 0.0 && cross(a - c, p - c) >= 0.0;
}

}  // namespace

std::vector<std::array<std::size_t, 3>> triangulate_polygon(std::span<const Vec2> polygon) {
  std::vector<std::array<std::size_t, 3>> triangles;
  if (polygon.size() < 3) return triangles;
  std::vector<std::size_t> ring(polygon.size());
  const bool ccw = signed_area(polygon) >= 0.0;
  for (std::size_t i = 0; i < ring.size(); ++i) ring[i] = ccw ? i : ring.size() - 1 - i;
  triangles.reserve(polygon.size() - 2);

  std::size_t misses = 0;
  std::size_t i = 0;
  while (ring.size() > 3) {
    const std::size_t n = ring.size();
    const std::size_t ia = ring[(i + n - 1) % n];
    const std::size_t ib = ring[i % n];
    const std::size_t ic = ring[(i + 1) % n];
    const Vec2 a = polygon[ia];
    const Vec2 b = polygon[ib];
    const Vec2 c = polygon[ic];
    bool ear = cross(b - a, c - b) > 0.0;  // convex corner
    for (std::size_t k = 0; ear && k < n; ++k) {
      const std::size_t idx = ring[k];
      if (idx == ia || idx == ib || idx == ic) continue;
      if (inside_triangle(polygon[idx], a, b, c)) ear = false;
    }
    if (ear) {
      triangles.push_back({ia, ib, ic});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i % n));
      misses = 0;
      if (i >= ring.size()) i = 0;
    } else {
      i = (i + 1) % n;
      if (++misses > n) {  // no ear found: self-intersecting or degenerate; fan what is left
        for (std::size_t k = 1; k + 1 < ring.size(); ++k) triangles.push_back({ring[0], ring[k], ring[k + 1]});
        return triangles;
      }
    }
  }
  triangles.push_back({ring[0], ring[1], ring[2]});
  return triangles;
}

}  // namespace hybridnav::render
