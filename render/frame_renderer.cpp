#include "render/frame_renderer.hpp"

#include "render/palette.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace hybridnav::render {

namespace {

constexpr float ghost_fade = 0.62F;

std::vector<Vec2> to_pixels(const ViewTransform& view, std::span<const Vec2> world) {
  std::vector<Vec2> out;
  out.reserve(world.size());
  for (const Vec2& p : world) out.push_back(view.to_pixel(p));
  return out;
}

// A point given in the robot's own frame (m, x forward, y left) in image pixels.
Vec2 robot_point(const ViewTransform& view, const RobotDrawing& robot, Vec2 local_m) {
  return view.to_pixel(robot.position_m + rotated(local_m, robot.theta_rad));
}

Vec2 controlled_point(const RobotDrawing& robot) {
  if (!robot.lookahead_m) return robot.position_m;
  return robot.position_m + unit_vector(robot.theta_rad) * *robot.lookahead_m;
}

void draw_obstacle(Canvas& canvas, const ObstacleBody& body, const ViewTransform& view) {
  std::vector<Vec2> outline_m;
  switch (body.shape) {
    case ObstacleBody::Shape::Box: {
      const double hx = 0.5 * body.size_x_m;
      const double hy = 0.5 * body.size_y_m;
      for (const Vec2 corner : {Vec2{hx, hy}, Vec2{-hx, hy}, Vec2{-hx, -hy}, Vec2{hx, -hy}}) {
        outline_m.push_back(body.center_m + rotated(corner, body.yaw_rad));
      }
      break;
    }
    case ObstacleBody::Shape::Disc:
      outline_m = ellipse_outline(body.center_m, body.radius_m, body.radius_m, 0.0,
                                  circle_segments(view.to_pixels(body.radius_m)));
      break;
    case ObstacleBody::Shape::Ellipse:
      outline_m = ellipse_outline(body.center_m, body.radius_x_m, body.radius_y_m, body.yaw_rad,
                                  circle_segments(view.to_pixels(std::max(body.radius_x_m, body.radius_y_m))));
      break;
    case ObstacleBody::Shape::Polygon:
      outline_m = body.polygon_m;
      break;
  }
  if (outline_m.size() < 3) return;
  const std::vector<Vec2> outline = to_pixels(view, outline_m);
  if (body.shape == ObstacleBody::Shape::Polygon) {
    canvas.fill_polygon(outline, body.fill);
  } else {
    canvas.fill_convex(outline, body.fill);
  }
  if (body.outline_width_px > 0.0) {
    canvas.stroke_polyline(outline, {body.outline, body.outline_width_px, true, 0.0, 0.0});
  }
}

void draw_robot_body(Canvas& canvas, const RobotDrawing& robot, Color accent, const ViewTransform& view) {
  const float fade = robot.ghost ? ghost_fade : 0.0F;
  const double r = robot.body_radius_m;
  const Vec2 center = view.to_pixel(robot.position_m);
  const double r_px = view.to_pixels(r);
  const Color body = faded(robot.body_color, fade);
  const Color edge = faded(mix(robot.body_color, colors::black, 0.45F), fade);
  const Color dark = faded(Color::rgb8(30, 30, 30), fade);

  // Body: a disc with a darker rim.
  canvas.fill_circle(center, r_px, body);
  canvas.stroke_circle(center, r_px, {edge, std::clamp(0.03 * r_px, 1.0, 2.0), true, 0.0, 0.0});

  // Wheels: black rounded-off rectangles on the axle, straddling the body edge.
  const double half_len = robot.wheel_radius_m;
  const double half_w = 0.5 * robot.wheel_width_m;
  for (const double side : {1.0, -1.0}) {
    const double yc = side * 0.5 * robot.axle_length_m;
    const Vec2 quad[4] = {
        robot_point(view, robot, {half_len, yc - half_w}), robot_point(view, robot, {half_len, yc + half_w}),
        robot_point(view, robot, {-half_len, yc + half_w}), robot_point(view, robot, {-half_len, yc - half_w})};
    canvas.fill_convex(quad, dark);
  }

  // Heading: a dark wedge pointing forward.
  const Vec2 wedge[3] = {robot_point(view, robot, {0.82 * r, 0.0}), robot_point(view, robot, {0.38 * r, 0.30 * r}),
                         robot_point(view, robot, {0.38 * r, -0.30 * r})};
  canvas.fill_convex(wedge, faded(Color::rgb8(40, 40, 40), fade));

  // LED: a dot in the robot's accent colour towards the back, with a white ring.
  const Vec2 led = robot_point(view, robot, {-0.45 * r, 0.0});
  const double led_r = std::max(1.5, 0.17 * r_px);
  canvas.fill_circle(led, led_r + std::max(1.0, 0.05 * r_px), faded(colors::white, fade));
  canvas.fill_circle(led, led_r, faded(accent, fade));
}

void draw_caption(Canvas& canvas, const Frame& frame, const ViewTransform& view, const FrameStyle& style) {
  if (frame.caption.empty()) return;
  const PixelRect arena = view.arena_rect();
  const double inset = 0.5 * style.border_width_px + 8.0;
  const double pad = 5.0;
  const TextExtent extent = canvas.measure_text(frame.caption, style.caption_size_px);
  const bool left = frame.caption_corner == Corner::TopLeft || frame.caption_corner == Corner::BottomLeft;
  const bool top = frame.caption_corner == Corner::TopLeft || frame.caption_corner == Corner::TopRight;
  const double x0 = left ? arena.left + inset : arena.right - inset - extent.width_px - 2.0 * pad;
  const double y0 = top ? arena.top + inset : arena.bottom - inset - extent.height_px - 2.0 * pad;
  const PixelRect box{x0, y0, x0 + extent.width_px + 2.0 * pad, y0 + extent.height_px + 2.0 * pad};
  canvas.fill_rect(box, colors::white.with_alpha(0.85F));
  TextStyle text;
  text.size_px = style.caption_size_px;
  text.color = style.caption_color;
  text.anchor = TextAnchor::TopLeft;
  canvas.draw_text({box.left + pad, box.top + pad}, frame.caption, text);
}

constexpr double band_pad_px = 8.0;
constexpr double symbol_w_base_px = 30.0;
constexpr double item_gap_base_px = 22.0;

// Legend symbols grow with the legend's font (FrameStyle::legend_size_px, 15 px by default).
double legend_k(const FrameStyle& style) { return style.legend_size_px / 15.0; }

double band_row_px(const FrameStyle& style) {
  return std::round(1.55 * std::max(style.legend_size_px, style.caption_size_px * 0.8));
}

// Legend entries in rows that fit `width` px: the index of each row's first entry.
std::vector<std::size_t> legend_rows(Canvas& canvas, const Frame& frame, const FrameStyle& style, double width) {
  std::vector<std::size_t> starts;
  double x = 0.0;
  for (std::size_t i = 0; i < frame.legend.size(); ++i) {
    const double k = legend_k(style);
    const double w =
        k * (symbol_w_base_px + 6.0) + canvas.measure_text(frame.legend[i].text, style.legend_size_px).width_px;
    if (starts.empty() || (x > 0.0 && x + w > width)) {
      starts.push_back(i);
      x = 0.0;
    }
    x += w + k * item_gap_base_px;
  }
  return starts;
}

void draw_legend_symbol(Canvas& canvas, const LegendItem& item, Vec2 c, double k) {
  const double h = 0.5 * symbol_w_base_px * k;
  switch (item.symbol) {
    case LegendItem::Symbol::Line: {
      const Vec2 line[2] = {{c.x - h, c.y}, {c.x + h, c.y}};
      canvas.stroke_polyline(line, {item.color, item.width_px, false, item.dash_px, item.gap_px});
      break;
    }
    case LegendItem::Symbol::Robot:
    case LegendItem::Symbol::Ghost: {
      const float fade = item.symbol == LegendItem::Symbol::Ghost ? ghost_fade : 0.0F;
      canvas.fill_circle(c, 8.0 * k, faded(colors::robotarium_orange, fade));
      canvas.stroke_circle(c, 8.0 * k,
                           {faded(mix(colors::robotarium_orange, colors::black, 0.45F), fade), k, true, 0.0, 0.0});
      canvas.fill_circle({c.x - 3.5 * k, c.y}, 3.0 * k, faded(colors::white, fade));
      canvas.fill_circle({c.x - 3.5 * k, c.y}, 2.2 * k, faded(item.color, fade));
      break;
    }
    case LegendItem::Symbol::Circle:
      canvas.stroke_circle(c, 8.0 * k, {item.color, 1.2 * k, true, 0.0, 0.0});
      break;
    case LegendItem::Symbol::Cross: {
      const double d = 6.0 * k;
      const Vec2 d1[2] = {{c.x - d, c.y - d}, {c.x + d, c.y + d}};
      const Vec2 d2[2] = {{c.x - d, c.y + d}, {c.x + d, c.y - d}};
      canvas.stroke_polyline(d1, {item.color, 2.0 * k, false, 0.0, 0.0});
      canvas.stroke_polyline(d2, {item.color, 2.0 * k, false, 0.0, 0.0});
      break;
    }
    case LegendItem::Symbol::Patch:
      canvas.fill_rect({c.x - 9.0 * k, c.y - 6.0 * k, c.x + 9.0 * k, c.y + 6.0 * k}, item.fill);
      canvas.stroke_rect({c.x - 9.0 * k, c.y - 6.0 * k, c.x + 9.0 * k, c.y + 6.0 * k},
                         {item.color, 1.2 * k, true, 0.0, 0.0});
      break;
  }
}

// Where the band's first rows put the scale bar and the note (rows counted from 0, the caption's).
struct BandHead {
  int bar_row{-1};           ///< row of the scale bar, right-aligned; -1: none
  int note_row{-1};          ///< row of the note; -1: none
  bool note_centred{false};  ///< the note sits between the caption and the scale bar on row 0
  int rows{1};               ///< rows before the legend
};

std::string scale_bar_label(double length_m) {
  char label[32];
  std::snprintf(label, sizeof label, "%g m", length_m);
  return label;
}

// The caption first; the scale bar on its row when both fit, else on the note's row or its own,
// so that nothing is drawn over the caption however small the image.
BandHead band_head(Canvas& canvas, const Frame& frame, const FrameStyle& style, double room_px, double bar_len_px) {
  constexpr double gap = 24.0;
  BandHead head;
  const double caption_w =
      frame.caption.empty()
          ? 0.0
          : canvas.measure_text(frame.caption, style.caption_size_px * 0.8, FontWeight::Bold).width_px;
  const double bar_w =
      frame.scale_bar_m > 0.0
          ? bar_len_px + 8.0 + canvas.measure_text(scale_bar_label(frame.scale_bar_m), style.legend_size_px).width_px
          : 0.0;
  const double note_w = frame.note.empty() ? 0.0 : canvas.measure_text(frame.note, style.legend_size_px * 0.9).width_px;
  if (frame.scale_bar_m > 0.0 && caption_w + gap + bar_w <= room_px) head.bar_row = 0;
  if (!frame.note.empty()) {
    if (head.bar_row == 0 && caption_w + 2.0 * gap + note_w + bar_w <= room_px) {
      head.note_row = 0;
      head.note_centred = true;
    } else {
      head.note_row = 1;
    }
  }
  if (frame.scale_bar_m > 0.0 && head.bar_row < 0) {
    head.bar_row = head.note_row == 1 && note_w + gap + bar_w <= room_px ? 1 : (head.note_row == 1 ? 2 : 1);
  }
  head.rows = 1 + std::max({0, head.bar_row, head.note_row});
  return head;
}

// The band below the arena: caption and (room permitting) scale bar on the first row, the legend below.
void draw_band(Canvas& canvas, const Frame& frame, const ViewTransform& view, const FrameStyle& style) {
  const PixelRect arena = view.arena_rect();
  const double left = std::max(band_pad_px, arena.left);
  const double right = std::min(static_cast<double>(view.image_size().width) - band_pad_px, arena.right);
  const double row = band_row_px(style);
  const double y0 = arena.bottom + 0.5 * style.border_width_px + band_pad_px + 0.5 * row;
  const double bar_len = frame.scale_bar_m > 0.0 ? view.to_pixels(frame.scale_bar_m) : 0.0;
  const BandHead head = band_head(canvas, frame, style, right - left, bar_len);
  TextStyle text;
  text.color = style.caption_color;
  text.anchor = TextAnchor::Left;
  double caption_right = left;
  if (!frame.caption.empty()) {
    text.size_px = style.caption_size_px * 0.8;
    text.weight = FontWeight::Bold;
    caption_right = canvas.draw_text({left, y0}, frame.caption, text).right;
  }
  double bar_left = right;
  if (head.bar_row >= 0) {
    const double y = y0 + head.bar_row * row;
    const std::string label = scale_bar_label(frame.scale_bar_m);
    text.size_px = style.legend_size_px;
    text.weight = FontWeight::Regular;
    const double label_w = canvas.measure_text(label, style.legend_size_px).width_px;
    const double x1 = std::round(right - label_w - 8.0);
    const double x0 = std::round(x1 - bar_len);
    if (head.bar_row == 0) bar_left = x0;
    const double k = legend_k(style);
    const double t = std::round(2.0 * k);
    canvas.fill_rect({x0, y - t, x1, y + t}, colors::black);
    canvas.fill_rect({x0, y - 3.0 * t, x0 + t, y + 3.0 * t}, colors::black);
    canvas.fill_rect({x1 - t, y - 3.0 * t, x1, y + 3.0 * t}, colors::black);
    canvas.draw_text({x1 + 6.0, y}, label, text);
  }
  if (head.note_row >= 0) {
    text.size_px = style.legend_size_px * 0.9;
    text.weight = FontWeight::Regular;
    text.color = Color::rgb8(90, 90, 90);
    const double w = canvas.measure_text(frame.note, text.size_px).width_px;
    if (head.note_centred) {
      canvas.draw_text({0.5 * (caption_right + bar_left) - 0.5 * w, y0}, frame.note, text);
    } else {
      canvas.draw_text({left, y0 + head.note_row * row}, frame.note, text);
    }
    text.color = style.caption_color;
  }
  double y = y0 + (head.rows - 1) * row;
  const std::vector<std::size_t> rows = legend_rows(canvas, frame, style, right - left);
  text.size_px = style.legend_size_px;
  text.weight = FontWeight::Regular;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    y += row;
    const std::size_t end = r + 1 < rows.size() ? rows[r + 1] : frame.legend.size();
    double x = left;
    const double k = legend_k(style);
    for (std::size_t i = rows[r]; i < end; ++i) {
      const LegendItem& item = frame.legend[i];
      draw_legend_symbol(canvas, item, {x + 0.5 * k * symbol_w_base_px, y}, k);
      x = canvas.draw_text({x + k * (symbol_w_base_px + 6.0), y}, item.text, text).right + k * item_gap_base_px;
    }
  }
}

bool has_band(const Frame& frame) { return !frame.legend.empty() || frame.scale_bar_m > 0.0; }

}  // namespace

double legend_band_px(Canvas& canvas, const Frame& frame, const FrameStyle& style, int width, int height) {
  if (!has_band(frame)) return 0.0;
  // The band is laid out over the arena's width, which depends on the band's height: iterate.
  const double margin = style.margin_px;
  const double aspect =
      frame.view.width_m() > 0.0 && frame.view.height_m() > 0.0 ? frame.view.width_m() / frame.view.height_m() : 1.6;
  double band = 0.0;
  for (int iteration = 0; iteration < 4; ++iteration) {
    const double room_x = static_cast<double>(width) - 2.0 * margin;
    const double room_y = static_cast<double>(height) - 2.0 * margin - band;
    const double arena_w = std::max(1.0, std::min(room_x, room_y * aspect));
    const double room = std::min(static_cast<double>(width) - 2.0 * band_pad_px, arena_w);
    const double bar_len =
        frame.scale_bar_m > 0.0 ? arena_w / std::max(frame.view.width_m(), 1e-9) * frame.scale_bar_m : 0.0;
    const double rows = static_cast<double>(band_head(canvas, frame, style, room, bar_len).rows) +
                        static_cast<double>(legend_rows(canvas, frame, style, room).size());
    const double next = std::ceil(rows * band_row_px(style) + band_pad_px + 0.5 * style.border_width_px);
    if (next <= band) break;
    band = next;
  }
  return band;
}

Color robot_accent(const Frame& frame, std::size_t index) {
  if (index < frame.robots.size() && frame.robots[index].accent_color) return *frame.robots[index].accent_color;
  return robot_color(index);
}

void draw_frame(Canvas& canvas, const Frame& frame, const ViewTransform& view, const FrameStyle& style) {
  const PixelRect arena = view.arena_rect();
  if (!(style.arena_fill == style.background)) canvas.fill_rect(arena, style.arena_fill);

  if (style.grid_spacing_m > 0.0) {
    const WorldBounds& b = view.bounds();
    const StrokeStyle grid{style.grid_color, 1.0, false, 0.0, 0.0};
    for (double x = std::ceil(b.x_min_m / style.grid_spacing_m) * style.grid_spacing_m; x <= b.x_max_m;
         x += style.grid_spacing_m) {
      const Vec2 line[2] = {view.to_pixel({x, b.y_min_m}), view.to_pixel({x, b.y_max_m})};
      canvas.stroke_polyline(line, grid);
    }
    for (double y = std::ceil(b.y_min_m / style.grid_spacing_m) * style.grid_spacing_m; y <= b.y_max_m;
         y += style.grid_spacing_m) {
      const Vec2 line[2] = {view.to_pixel({b.x_min_m, y}), view.to_pixel({b.x_max_m, y})};
      canvas.stroke_polyline(line, grid);
    }
  }

  for (const ObstacleBody& body : frame.obstacles) draw_obstacle(canvas, body, view);

  for (const Curve& curve : frame.curves) {
    canvas.stroke_polyline(to_pixels(view, curve.points_m),
                           {curve.color, curve.width_px, curve.closed, curve.dash_px, curve.gap_px});
  }

  for (std::size_t i = 0; i < frame.robots.size(); ++i) {
    if (frame.robots[i].ghost) draw_robot_body(canvas, frame.robots[i], robot_accent(frame, i), view);
  }

  for (const Trail& trail : frame.trails) {
    const Color color = trail.color.value_or(robot_accent(frame, trail.robot));
    canvas.stroke_polyline(to_pixels(view, trail.points_m), {color, trail.width_px, false, 0.0, 0.0});
  }

  for (const FormationLink& link : frame.links) {
    for (const std::size_t index : {link.robot_a, link.robot_b}) {
      if (index >= frame.robots.size()) {
        throw std::out_of_range("formation link " + std::to_string(link.robot_a) + "-" + std::to_string(link.robot_b) +
                                ": robot " + std::to_string(index) + " does not exist (the frame has " +
                                std::to_string(frame.robots.size()) + " robots)");
      }
    }
    auto end = [&](std::size_t index) {
      const RobotDrawing& robot = frame.robots[index];
      return view.to_pixel(link.between_controlled_points ? controlled_point(robot) : robot.position_m);
    };
    const Vec2 segment[2] = {end(link.robot_a), end(link.robot_b)};
    canvas.stroke_polyline(segment, {link.color, link.width_px, false, link.dash_px, link.gap_px});
  }

  for (const GoalMarker& goal : frame.goals) {
    const Color color = goal.color.value_or(goal.robot ? robot_accent(frame, *goal.robot) : colors::black);
    const Vec2 c = view.to_pixel(goal.position_m);
    const double h = 0.5 * goal.size_px;
    switch (goal.style) {
      case GoalMarker::Style::Cross: {
        const double w = std::max(1.5, goal.size_px / 6.0);
        const Vec2 d1[2] = {{c.x - h, c.y - h}, {c.x + h, c.y + h}};
        const Vec2 d2[2] = {{c.x - h, c.y + h}, {c.x + h, c.y - h}};
        canvas.stroke_polyline(d1, {color, w, false, 0.0, 0.0});
        canvas.stroke_polyline(d2, {color, w, false, 0.0, 0.0});
        break;
      }
      case GoalMarker::Style::Target:
        canvas.stroke_circle(c, h, {color, std::max(1.5, goal.size_px / 8.0), true, 0.0, 0.0});
        canvas.fill_circle(c, std::max(1.5, goal.size_px / 7.0), color);
        break;
      case GoalMarker::Style::Dot:
        canvas.fill_circle(c, h, color);
        break;
    }
  }

  // Collision circles under the live robots, then the robots, then their controlled points.
  for (std::size_t i = 0; i < frame.robots.size(); ++i) {
    const RobotDrawing& robot = frame.robots[i];
    if (robot.ghost || !robot.collision_radius_m) continue;
    canvas.stroke_circle(view.to_pixel(controlled_point(robot)), view.to_pixels(*robot.collision_radius_m),
                         {robot_accent(frame, i).with_alpha(0.45F), 1.0, true, 0.0, 0.0});
  }
  for (std::size_t i = 0; i < frame.robots.size(); ++i) {
    if (!frame.robots[i].ghost) draw_robot_body(canvas, frame.robots[i], robot_accent(frame, i), view);
  }
  for (const RobotDrawing& robot : frame.robots) {
    if (robot.ghost || !robot.lookahead_m) continue;
    const Vec2 p = view.to_pixel(controlled_point(robot));
    const double r = std::max(2.0, view.to_pixels(0.006));
    canvas.fill_circle(p, r + 1.0, colors::white);
    canvas.fill_circle(p, r, Color::rgb8(20, 20, 20));
  }

  // Labels: robot numbers up-right of each body, then free labels; all with a white halo.
  for (std::size_t i = 0; i < frame.robots.size(); ++i) {
    const RobotDrawing& robot = frame.robots[i];
    const std::string text = robot.label.value_or(std::to_string(i + 1));
    if (robot.ghost || text.empty()) continue;
    const Vec2 c = view.to_pixel(robot.position_m);
    const double d = 0.71 * view.to_pixels(robot.body_radius_m) + 1.0;
    TextStyle label;
    label.size_px = style.robot_label_size_px;
    label.weight = FontWeight::Bold;
    label.color = robot_accent(frame, i);
    label.anchor = TextAnchor::BottomLeft;
    label.halo = colors::white;
    label.halo_px = 2;
    canvas.draw_text({c.x + d, c.y - d + 0.2 * style.robot_label_size_px}, text, label);
  }
  for (const TextLabel& free_label : frame.labels) {
    TextStyle label;
    label.size_px = free_label.size_px;
    label.weight = free_label.weight;
    label.color = free_label.color;
    label.anchor = free_label.anchor;
    if (free_label.halo) label.halo = colors::white;
    canvas.draw_text(view.to_pixel(free_label.position_m), free_label.text, label);
  }

  if (style.border_width_px > 0.0)
    canvas.stroke_rect(arena, {style.border_color, style.border_width_px, true, 0.0, 0.0});
  if (has_band(frame)) {
    draw_band(canvas, frame, view, style);
  } else {
    draw_caption(canvas, frame, view, style);
  }
}

FrameRenderer::FrameRenderer(ImageSize size, FrameStyle style)
    : size_(size),
      style_(std::move(style)),
      painter_(std::make_unique<OffscreenPainter>(size, style_.fonts, style_.msaa_samples)) {}

FrameRenderer::~FrameRenderer() = default;

ViewTransform FrameRenderer::view_transform(const WorldBounds& view) const {
  return ViewTransform(view, size_, style_.margin_px);
}

const Frame& FrameRenderer::fitted(const Frame& frame) {
  // Small images: the legend entries go first, then the whole band (caption back in the corner),
  // so that the band keeps to a fifth of the height.
  const double limit = 0.2 * static_cast<double>(size_.height);
  if (legend_band_px(painter_->canvas(), frame, style_, size_.width, size_.height) <= limit) return frame;
  fitted_ = frame;
  fitted_.legend.clear();
  if (legend_band_px(painter_->canvas(), fitted_, style_, size_.width, size_.height) > limit) {
    fitted_.scale_bar_m = 0.0;
    fitted_.note.clear();
  }
  return fitted_;
}

ViewTransform FrameRenderer::view_transform(const Frame& frame) {
  const Frame& f = fitted(frame);
  return ViewTransform(f.view, size_, style_.margin_px,
                       legend_band_px(painter_->canvas(), f, style_, size_.width, size_.height));
}

Image FrameRenderer::render(const Frame& frame) {
  Image image;
  render_into(frame, image);
  return image;
}

void FrameRenderer::render_into(const Frame& frame, Image& out) {
  const ViewTransform view = view_transform(frame);
  const Frame& f = fitted(frame);
  draw_frame(painter_->begin(), f, view, style_);
  painter_->finish(style_.background, out);
}

std::string FrameRenderer::gl_description() const { return painter_->gl_description(); }

}  // namespace hybridnav::render
