#include "render/canvas.hpp"

#include "render/polygon_triangulation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hybridnav::render {

namespace {

constexpr double miter_limit = 2.0;  // miter length / half width beyond which a join is bevelled

Vec2 left_normal(Vec2 from, Vec2 to) {
  const Vec2 d = to - from;
  const double len = length(d);
  return {-d.y / len, d.x / len};
}

bool finite(Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

// Drops non-finite points and points closer than min_step to the previously kept one.
void simplify(std::span<const Vec2> in, double min_step, std::vector<Vec2>& out) {
  out.clear();
  for (const Vec2& p : in) {
    if (!finite(p)) continue;
    if (!out.empty() && length(p - out.back()) < min_step) continue;
    out.push_back(p);
  }
  // Keep the true end point of a long run of tiny steps.
  if (!in.empty() && finite(in.back()) && out.size() >= 2 && !(out.back() == in.back())) out.back() = in.back();
}

struct Offsets {
  double x;  // horizontal anchor factor: 0 left, 0.5 centre, 1 right
  int v;     // 0 top, 1 centre, 2 bottom, 3 baseline
};

Offsets anchor_offsets(TextAnchor anchor) {
  switch (anchor) {
    case TextAnchor::TopLeft:
      return {0.0, 0};
    case TextAnchor::Top:
      return {0.5, 0};
    case TextAnchor::TopRight:
      return {1.0, 0};
    case TextAnchor::Left:
      return {0.0, 1};
    case TextAnchor::Center:
      return {0.5, 1};
    case TextAnchor::Right:
      return {1.0, 1};
    case TextAnchor::BottomLeft:
      return {0.0, 2};
    case TextAnchor::Bottom:
      return {0.5, 2};
    case TextAnchor::BottomRight:
      return {1.0, 2};
    case TextAnchor::BaselineLeft:
      return {0.0, 3};
    case TextAnchor::Baseline:
      return {0.5, 3};
    case TextAnchor::BaselineRight:
      return {1.0, 3};
  }
  return {0.0, 3};
}

// What one text may draw: longer lines end in an ellipsis and further lines are dropped, so that
// no label (a robot's name, a run's folder, a caption) costs more than a picture can show.
constexpr std::size_t kMaxLineChars = 300;
constexpr std::size_t kMaxLines = 40;

std::vector<std::u32string> split_lines(std::string_view text) {
  std::vector<std::u32string> lines(1);
  // Enough bytes for kMaxLines full lines of 4-byte characters: the rest is never decoded.
  const std::size_t max_bytes = 4 * (kMaxLineChars + 1) * kMaxLines;
  for (char32_t c : decode_utf8(text.substr(0, std::min(text.size(), max_bytes)))) {
    if (c == U'\n') {
      if (lines.size() == kMaxLines) break;
      lines.emplace_back();
    } else if (c != U'\r') {
      if (lines.back().size() < kMaxLineChars) {
        lines.back().push_back(c);
      } else if (lines.back().size() == kMaxLineChars) {
        lines.back().back() = U'\u2026';
        lines.back().push_back(U'\0');  // marks the line as cut
      }
    }
  }
  for (auto& line : lines) {
    if (!line.empty() && line.back() == U'\0') line.pop_back();
  }
  return lines;
}

double line_width(FontAtlas& fonts, const std::u32string& line, double size_px, FontWeight weight) {
  double pen = 0.0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (i > 0) pen += fonts.kerning(weight, size_px, line[i - 1], line[i]);
    pen += fonts.glyph(weight, size_px, line[i]).advance;
  }
  return pen;
}

}  // namespace

int circle_segments(double radius_px) {
  if (!(radius_px > 0.05)) return 12;
  const double step = 2.0 * std::acos(1.0 - 0.05 / radius_px);
  return std::clamp(static_cast<int>(std::ceil(2.0 * std::numbers::pi / step)), 12, 720);
}

std::vector<Vec2> ellipse_outline(Vec2 center, double radius_x, double radius_y, double angle_rad, int segments) {
  std::vector<Vec2> points(static_cast<std::size_t>(std::max(segments, 3)));
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double t = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(points.size());
    const double ex = radius_x * std::cos(t);
    const double ey = radius_y * std::sin(t);
    points[i] = {center.x + c * ex - s * ey, center.y + s * ex + c * ey};
  }
  return points;
}

Canvas::Canvas(FontAtlas& fonts) : fonts_(&fonts) {}

void Canvas::push(Vec2 p, Color c) {
  list_.vertices.push_back(Vertex{static_cast<float>(p.x), static_cast<float>(p.y), -1.0F, -1.0F, to_byte(c.r),
                                  to_byte(c.g), to_byte(c.b), to_byte(c.a)});
}

void Canvas::fill_triangle(Vec2 a, Vec2 b, Vec2 c, Color color) {
  if (!finite(a) || !finite(b) || !finite(c) || color.a <= 0.0F) return;
  push(a, color);
  push(b, color);
  push(c, color);
}

void Canvas::fill_convex(std::span<const Vec2> polygon_px, Color color) {
  for (std::size_t i = 1; i + 1 < polygon_px.size(); ++i) {
    fill_triangle(polygon_px[0], polygon_px[i], polygon_px[i + 1], color);
  }
}

void Canvas::fill_polygon(std::span<const Vec2> polygon_px, Color color) {
  for (const auto& t : triangulate_polygon(polygon_px)) {
    fill_triangle(polygon_px[t[0]], polygon_px[t[1]], polygon_px[t[2]], color);
  }
}

void Canvas::fill_rect(const PixelRect& rect, Color color) {
  const Vec2 corners[4] = {
      {rect.left, rect.top}, {rect.right, rect.top}, {rect.right, rect.bottom}, {rect.left, rect.bottom}};
  fill_convex(corners, color);
}

void Canvas::fill_circle(Vec2 center_px, double radius_px, Color color) {
  if (!(radius_px > 0.0)) return;
  const std::vector<Vec2> outline = ellipse_outline(center_px, radius_px, radius_px, 0.0, circle_segments(radius_px));
  fill_convex(outline, color);
}

void Canvas::stroke_rect(const PixelRect& rect, const StrokeStyle& style) {
  const Vec2 corners[4] = {
      {rect.left, rect.top}, {rect.right, rect.top}, {rect.right, rect.bottom}, {rect.left, rect.bottom}};
  StrokeStyle closed = style;
  closed.closed = true;
  stroke_polyline(corners, closed);
}

void Canvas::stroke_circle(Vec2 center_px, double radius_px, const StrokeStyle& style) {
  if (!(radius_px > 0.0)) return;
  const std::vector<Vec2> outline = ellipse_outline(center_px, radius_px, radius_px, 0.0, circle_segments(radius_px));
  StrokeStyle closed = style;
  closed.closed = true;
  stroke_polyline(outline, closed);
}

void Canvas::stroke_polyline(std::span<const Vec2> points_px, const StrokeStyle& style) {
  if (!(style.width_px > 0.0) || style.color.a <= 0.0F) return;
  Color color = style.color;
  double width = style.width_px;
  if (width < 1.0) {  // sub-pixel lines: keep 1 px of geometry for the samples, fade by the width
    color.a *= static_cast<float>(width);
    width = 1.0;
  }
  std::vector<Vec2> points;
  simplify(points_px, 0.05, points);
  bool closed = style.closed;
  if (closed && points.size() >= 2 && length(points.back() - points.front()) < 0.05) points.pop_back();
  if (points.size() < 2) return;

  if (!(style.dash_px > 0.0) || !(style.gap_px > 0.0)) {
    stroke_solid(points, closed && points.size() >= 3, 0.5 * width, color);
    return;
  }
  if (closed) points.push_back(points.front());
  // Walk the arc length, emitting dash pieces as open polylines.
  std::vector<Vec2> piece;
  bool on = true;
  double left = style.dash_px;
  piece.push_back(points.front());
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    Vec2 a = points[i];
    const Vec2 b = points[i + 1];
    double seg = length(b - a);
    while (seg > left) {
      const Vec2 cut = a + (b - a) * (left / seg);
      if (on) {
        piece.push_back(cut);
        stroke_solid(piece, false, 0.5 * width, color);
        piece.clear();
      } else {
        piece.assign(1, cut);
      }
      seg -= left;
      a = cut;
      on = !on;
      left = on ? style.dash_px : style.gap_px;
    }
    left -= seg;
    if (on) piece.push_back(b);
  }
  if (on && piece.size() >= 2) stroke_solid(piece, false, 0.5 * width, color);
}

void Canvas::stroke_solid(std::span<const Vec2> p, bool closed, double half_width, Color color) {
  const std::size_t n = p.size();
  if (n < 2) return;
  const std::size_t segments = closed ? n : n - 1;
  std::vector<Vec2>& normals = scratch_;
  normals.resize(segments);
  for (std::size_t s = 0; s < segments; ++s) normals[s] = left_normal(p[s], p[(s + 1) % n]);

  struct Join {
    Vec2 in_left, in_right, out_left, out_right;
  };
  auto join_at = [&](std::size_t i) {
    const bool has_prev = closed || i > 0;
    const bool has_next = closed || i + 1 < n;
    Join j{};
    if (!has_prev || !has_next) {
      const Vec2 nn = has_next ? normals[i] : normals[segments - 1];
      j.in_left = j.out_left = p[i] + nn * half_width;
      j.in_right = j.out_right = p[i] - nn * half_width;
      return j;
    }
    const Vec2 np = normals[(i + segments - 1) % segments];
    const Vec2 nn = normals[i % segments];
    const Vec2 m = np + nn;
    const double ml = length(m);
    const double cos_half = ml * 0.5;  // cosine of half the turning angle
    if (ml > 1e-9 && cos_half > 1.0 / miter_limit) {
      const Vec2 miter = m * (half_width / (ml * cos_half));
      j.in_left = j.out_left = p[i] + miter;
      j.in_right = j.out_right = p[i] - miter;
    } else {  // bevel: separate ends plus a triangle on each side to close the gap
      j.in_left = p[i] + np * half_width;
      j.in_right = p[i] - np * half_width;
      j.out_left = p[i] + nn * half_width;
      j.out_right = p[i] - nn * half_width;
      fill_triangle(p[i], j.in_left, j.out_left, color);
      fill_triangle(p[i], j.in_right, j.out_right, color);
    }
    return j;
  };

  Join first = join_at(0);
  Join current = first;
  for (std::size_t s = 0; s < segments; ++s) {
    const std::size_t next_index = (s + 1) % n;
    const Join next = (closed && next_index == 0) ? first : join_at(next_index);
    fill_triangle(current.out_left, current.out_right, next.in_right, color);
    fill_triangle(current.out_left, next.in_right, next.in_left, color);
    current = next;
  }
}

TextExtent Canvas::measure_text(std::string_view text, double size_px, FontWeight weight) {
  const std::vector<std::u32string> lines = split_lines(text);
  const FontMetrics m = fonts_->metrics(weight, size_px);
  TextExtent e;
  for (const auto& line : lines) e.width_px = std::max(e.width_px, line_width(*fonts_, line, size_px, weight));
  e.ascender_px = m.ascender;
  e.descender_px = m.descender;
  e.height_px = m.ascender + m.descender + static_cast<double>(lines.size() - 1) * m.line_height;
  return e;
}

PixelRect Canvas::draw_text(Vec2 anchor_px, std::string_view text, const TextStyle& style) {
  if (!finite(anchor_px)) return {};
  const std::vector<std::u32string> lines = split_lines(text);
  const FontMetrics m = fonts_->metrics(style.weight, style.size_px);
  std::vector<double> widths;
  double block_width = 0.0;
  for (const auto& line : lines) {
    widths.push_back(line_width(*fonts_, line, style.size_px, style.weight));
    block_width = std::max(block_width, widths.back());
  }
  const double block_height = m.ascender + m.descender + static_cast<double>(lines.size() - 1) * m.line_height;
  const Offsets o = anchor_offsets(style.anchor);
  // Local frame: origin at the anchor, x along the text, y down across lines (before rotation).
  const double left = -o.x * block_width;
  double top = 0.0;
  switch (o.v) {
    case 0:
      top = 0.0;
      break;
    case 1:
      top = -0.5 * block_height;
      break;
    case 2:
      top = -block_height;
      break;
    default:
      top = -m.ascender;
      break;
  }
  const Vec2 anchor{std::round(anchor_px.x), std::round(anchor_px.y)};
  auto to_pixel = [&](Vec2 local) {
    return style.vertical ? Vec2{anchor.x + local.y, anchor.y - local.x} : Vec2{anchor.x + local.x, anchor.y + local.y};
  };

  std::vector<Vec2> halo_offsets;
  if (style.halo) {
    const int r = std::clamp(style.halo_px, 1, 3);
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        if ((dx != 0 || dy != 0) && dx * dx + dy * dy <= r * r + r) halo_offsets.push_back({double(dx), double(dy)});
      }
    }
  }
  for (int pass = style.halo ? 0 : 1; pass < 2; ++pass) {
    const std::vector<Vec2> offsets = pass == 0 ? halo_offsets : std::vector<Vec2>{{0.0, 0.0}};
    const Color color = pass == 0 ? *style.halo : style.color;
    for (const Vec2& offset : offsets) {
      for (std::size_t li = 0; li < lines.size(); ++li) {
        const double x0 = std::round(left + o.x * (block_width - widths[li]));
        const double baseline = std::round(top + m.ascender + static_cast<double>(li) * m.line_height);
        const Vec2 origin_local{x0, baseline};
        const Vec2 origin_px = to_pixel(origin_local) + offset;
        glyph_quads(origin_px, lines[li], style, color);
      }
    }
  }
  const Vec2 a = to_pixel({left, top});
  const Vec2 b = to_pixel({left + block_width, top + block_height});
  return {std::min(a.x, b.x), std::min(a.y, b.y), std::max(a.x, b.x), std::max(a.y, b.y)};
}

void Canvas::glyph_quads(Vec2 origin, const std::u32string& text, const TextStyle& style, Color color) {
  const std::uint8_t rgba[4] = {to_byte(color.r), to_byte(color.g), to_byte(color.b), to_byte(color.a)};
  double pen = 0.0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (i > 0) pen += fonts_->kerning(style.weight, style.size_px, text[i - 1], text[i]);
    const Glyph& g = fonts_->glyph(style.weight, style.size_px, text[i]);
    if (g.width > 0 && g.height > 0) {
      // Glyph box in local text coordinates (x along the text, y down), whole pixels.
      const double lx0 = std::round(pen) + g.bearing_x;
      const double ly0 = -static_cast<double>(g.bearing_y);
      const double lx1 = lx0 + g.width;
      const double ly1 = ly0 + g.height;
      auto corner = [&](double lx, double ly, double u, double v) {
        const Vec2 p = style.vertical ? Vec2{origin.x + ly, origin.y - lx} : Vec2{origin.x + lx, origin.y + ly};
        list_.vertices.push_back(Vertex{static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(u),
                                        static_cast<float>(v), rgba[0], rgba[1], rgba[2], rgba[3]});
      };
      const double u0 = g.atlas_x;
      const double v0 = g.atlas_y;
      const double u1 = g.atlas_x + g.width;
      const double v1 = g.atlas_y + g.height;
      corner(lx0, ly0, u0, v0);
      corner(lx1, ly0, u1, v0);
      corner(lx1, ly1, u1, v1);
      corner(lx0, ly0, u0, v0);
      corner(lx1, ly1, u1, v1);
      corner(lx0, ly1, u0, v1);
    }
    pen += g.advance;
  }
}

}  // namespace hybridnav::render
