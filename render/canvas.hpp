#pragma once
// Pixel-space 2-D drawing: filled shapes, antialiasing-ready stroked polylines (expanded to triangles,
// since core-profile GL has no wide lines) and FreeType text. It only records triangles into a DrawList;
// a Rasterizer turns the list into pixels. Coordinates are image pixels: x right, y down, origin top-left.

#include "render/color.hpp"
#include "render/draw_list.hpp"
#include "render/font_atlas.hpp"
#include "render/pixel_rect.hpp"
#include "render/text_style.hpp"
#include "render/vec2.hpp"

#include <span>
#include <string_view>
#include <vector>

namespace hybridnav::render {

/// How a polyline is stroked.
struct StrokeStyle {
  Color color{colors::black};
  double width_px{1.0};  ///< full line width (px); widths below 1 px are drawn 1 px wide, proportionally fainter
  bool closed{false};    ///< join the last point back to the first
  double dash_px{0.0};   ///< dash length (px); 0 draws a solid line
  double gap_px{0.0};    ///< gap between dashes (px)
};

/// Records pixel-space geometry and text into a DrawList; not thread-safe; keeps a reference to the atlas.
class Canvas {
 public:
  /// A canvas drawing text with glyphs from `fonts` (which must outlive the canvas).
  explicit Canvas(FontAtlas& fonts);

  /// Forgets everything recorded (keeps capacity, so reuse is cheap).
  void clear() { list_.clear(); }
  /// Everything recorded since the last clear(), in drawing order.
  const DrawList& draw_list() const { return list_; }
  /// The glyph atlas text is drawn from.
  FontAtlas& fonts() { return *fonts_; }

  /// Fills triangle abc (px).
  void fill_triangle(Vec2 a, Vec2 b, Vec2 c, Color color);
  /// Fills a convex polygon given by its vertices in order (px).
  void fill_convex(std::span<const Vec2> polygon_px, Color color);
  /// Fills any simple polygon, convex or not, given by its vertices in order (px).
  void fill_polygon(std::span<const Vec2> polygon_px, Color color);
  /// Fills an axis-aligned rectangle (px).
  void fill_rect(const PixelRect& rect, Color color);
  /// Fills a disc of centre and radius in px.
  void fill_circle(Vec2 center_px, double radius_px, Color color);
  /// Strokes a polyline through points (px) with miter joins (bevelled at sharp turns) and butt caps.
  void stroke_polyline(std::span<const Vec2> points_px, const StrokeStyle& style);
  /// Strokes the outline of an axis-aligned rectangle (px), centred on its edges.
  void stroke_rect(const PixelRect& rect, const StrokeStyle& style);
  /// Strokes a circle of centre and radius in px.
  void stroke_circle(Vec2 center_px, double radius_px, const StrokeStyle& style);

  /// Size of a text block (lines split at '\n') at size_px without drawing it (px).
  TextExtent measure_text(std::string_view text, double size_px, FontWeight weight = FontWeight::Regular);
  /// Draws text with its anchor point at anchor_px (px, snapped to whole pixels so glyphs stay crisp);
  /// returns the bounding box of the block (px).
  PixelRect draw_text(Vec2 anchor_px, std::string_view text, const TextStyle& style);

 private:
  void push(Vec2 p, Color c);
  void stroke_solid(std::span<const Vec2> points, bool closed, double half_width, Color color);
  void glyph_quads(Vec2 origin, const std::u32string& text, const TextStyle& style, Color color);

  FontAtlas* fonts_;
  DrawList list_;
  std::vector<Vec2> scratch_;
};

/// Number of segments that approximate a circle of radius_px within 0.05 px (12..720).
int circle_segments(double radius_px);

/// Points of an ellipse outline (any frame): centre, semi-axes, rotation angle_rad from +x toward +y.
std::vector<Vec2> ellipse_outline(Vec2 center, double radius_x, double radius_y, double angle_rad, int segments);

}  // namespace hybridnav::render
