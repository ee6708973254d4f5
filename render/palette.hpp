#pragma once
// Per-robot accent colours, so that a robot's trail, label and LED dot match in every figure.

#include "render/color.hpp"

#include <cstddef>

namespace hybridnav::render {

/// Number of distinct colours before robot_color() repeats.
inline constexpr std::size_t robot_palette_size = 10;

/// Accent colour of robot `index` (0-based): dark, saturated, distinct from the orange body and
/// legible on white; cycles after robot_palette_size robots.
Color robot_color(std::size_t index);

/// Colour c faded toward white by `amount` in [0, 1] (0: unchanged, 1: white); alpha kept.
Color faded(Color c, float amount);

}  // namespace hybridnav::render
