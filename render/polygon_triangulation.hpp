#pragma once
// Ear-clipping triangulation of simple polygons (any orientation, convex or not).

#include "render/vec2.hpp"

#include <array>
#include <span>
#include <vector>

namespace hybridnav::render {

/// Triangles (index triples into `polygon`) covering a simple polygon given by its vertices in order
/// (any frame, either orientation); a self-intersecting remainder is fanned instead of failing.
std::vector<std::array<std::size_t, 3>> triangulate_polygon(std::span<const Vec2> polygon);

/// Signed area of a polygon (units of the points squared; positive for counter-clockwise in a y-up frame).
double signed_area(std::span<const Vec2> polygon);

}  // namespace hybridnav::render
