#pragma once
// How a piece of text is placed and drawn.

#include "render/color.hpp"
#include "render/font_atlas.hpp"

#include <optional>

namespace hybridnav::render {

/// Which point of the text block sits at the anchor position. Top/Center/Bottom use the font's
/// ascender and descender; Baseline* put the first line's baseline at the anchor.
enum class TextAnchor {
  TopLeft,
  Top,
  TopRight,
  Left,
  Center,
  Right,
  BottomLeft,
  Bottom,
  BottomRight,
  BaselineLeft,
  Baseline,
  BaselineRight,
};

/// Size, face, colour, anchor and orientation of drawn text.
struct TextStyle {
  double size_px{14.0};  ///< font size (px, the em height)
  FontWeight weight{FontWeight::Regular};
  Color color{colors::black};
  TextAnchor anchor{TextAnchor::BaselineLeft};
  bool vertical{false};         ///< rotated 90 degrees counter-clockwise (reads bottom to top)
  std::optional<Color> halo{};  ///< outline drawn behind the glyphs, for legibility over lines
  int halo_px{1};               ///< halo thickness (px, 1..3)
};

/// Size of a laid-out text block (px).
struct TextExtent {
  double width_px{0.0};
  double height_px{0.0};  ///< ascender + descender + line gaps
  double ascender_px{0.0};
  double descender_px{0.0};
};

}  // namespace hybridnav::render
