#pragma once
// The geometry a Canvas records and the rasterizer draws: a flat list of triangles in pixel coordinates.

#include <cstdint>
#include <vector>

namespace hybridnav::render {

/// One triangle corner: position (px, y down), atlas texel (u, v; u < 0 for solid colour) and RGBA8 colour.
struct Vertex {
  float x{0.0F};
  float y{0.0F};
  float u{-1.0F};
  float v{-1.0F};
  std::uint8_t r{0};
  std::uint8_t g{0};
  std::uint8_t b{0};
  std::uint8_t a{255};
};
static_assert(sizeof(Vertex) == 20, "Vertex must be tightly packed for the GL vertex buffer");

/// Triangles in drawing order (three vertices each); later triangles are blended over earlier ones.
struct DrawList {
  std::vector<Vertex> vertices{};

  /// Number of triangles recorded.
  std::size_t triangle_count() const { return vertices.size() / 3; }
  /// Removes all triangles (keeps capacity).
  void clear() { vertices.clear(); }
};

}  // namespace hybridnav::render
