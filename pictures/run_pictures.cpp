#include "pictures/run_pictures.hpp"

#include "common/file_output.hpp"
#include "worlds/scenario_fields.hpp"

#include "common/number_text.hpp"
#include "controller/controller.hpp"

#include "pictures/zero_set.hpp"
#include "render/palette.hpp"
#include "render/png_file.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <future>
#include <set>
#include <system_error>

namespace hybridnav::pictures {

namespace fs = std::filesystem;
namespace r = hybridnav::render;
namespace c = hybridnav::controller;

namespace {

PlaneBox arena_box(const worlds::Arena& a) { return {a.x_min_m, a.x_max_m, a.y_min_m, a.y_max_m}; }

ZeroSetSettings curve_options() {
  ZeroSetSettings o;
  o.cells_along_longer_side = 1200;  // ~2.7 mm cells on a 3.2 m arena (about 1 px at 384 px/m)
  o.simplify_tolerance = 1e-5;       // 0.004 px at 384 px/m: straight runs collapse, curves stay smooth
  return o;
}

std::vector<r::Vec2> to_vec2(const std::vector<PlanePoint>& points) {
  std::vector<r::Vec2> out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back({p.x, p.y});
  return out;
}

r::ObstacleBody obstacle_body(const worlds::ObstacleGeometry& g) {
  using K = worlds::ObstacleGeometry::Kind;
  r::ObstacleBody b;
  b.center_m = {g.center_x_m, g.center_y_m};
  b.yaw_rad = g.yaw_rad;
  switch (g.kind) {
    case K::Box:
      b.shape = r::ObstacleBody::Shape::Box;
      b.size_x_m = g.size_x_m;
      b.size_y_m = g.size_y_m;
      break;
    case K::Disc:
      b.shape = r::ObstacleBody::Shape::Disc;
      b.radius_m = g.radius_m;
      break;
    case K::Ellipse:
      b.shape = r::ObstacleBody::Shape::Ellipse;
      b.radius_x_m = g.radius_x_m;
      b.radius_y_m = g.radius_y_m;
      break;
    case K::None:
      break;
  }
  return b;
}

std::string format_g(double v) { return common::significant_text(v, 6); }

// Decimals (1..3) that write t exactly, to a micro-second; 3 for anything finer.
int time_decimals(double t_s) {
  for (int d = 1; d < 3; ++d) {
    const double scaled = t_s * std::pow(10.0, d);
    if (std::abs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, std::abs(scaled))) return d;
  }
  return 3;
}

std::string time_text(double t_s) { return common::fixed_text(t_s, time_decimals(t_s)); }

// Liang-Barsky: clips segment ab to the bounds; false when nothing is left.
bool clip_segment(r::Vec2& a, r::Vec2& b, const r::WorldBounds& w) {
  double t0 = 0.0, t1 = 1.0;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - w.x_min_m, w.x_max_m - a.x, a.y - w.y_min_m, w.y_max_m - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
  }
  if (t0 > t1) return false;
  const r::Vec2 a0 = a;
  a = {a0.x + t0 * dx, a0.y + t0 * dy};
  b = {a0.x + t1 * dx, a0.y + t1 * dy};
  return true;
}

// The parts of a curve inside the bounds (cropped views), as open polylines.
std::vector<r::Curve> clipped(const r::Curve& curve, const r::WorldBounds& w) {
  std::vector<r::Curve> out;
  std::vector<r::Vec2> pts = curve.points_m;
  if (curve.closed && !pts.empty()) pts.push_back(pts.front());
  r::Curve piece = curve;
  piece.closed = false;
  piece.points_m.clear();
  const auto flush = [&] {
    if (piece.points_m.size() >= 2) out.push_back(piece);
    piece.points_m.clear();
  };
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    r::Vec2 a = pts[i], b = pts[i + 1];
    if (!clip_segment(a, b, w)) {
      flush();
      continue;
    }
    if (!piece.points_m.empty() && (piece.points_m.back().x != a.x || piece.points_m.back().y != a.y)) flush();
    if (piece.points_m.empty()) piece.points_m.push_back(a);
    piece.points_m.push_back(b);
  }
  flush();
  return out;
}

}  // namespace

r::FrameStyle scaled_frame_style(double scale) {
  r::FrameStyle f;
  const double k = std::clamp(scale, 0.25, 8.0);
  f.margin_px *= k;
  f.border_width_px *= k;
  f.robot_label_size_px *= k;
  f.caption_size_px *= k;
  f.legend_size_px *= k;
  return f;
}

// ---------------------------------------------------------------------------------------------

RunPictures::RunPictures(engine::RunFolderContents log, PictureStyle style) : log_(std::move(log)), style_(style) {
  const double k = std::clamp(style_.scale, 0.25, 8.0);
  style_.patrol_width_px *= k;
  style_.workspace_width_px *= k;
  style_.obstacle_zero_set_width_px *= k;
  style_.dash_px *= k;
  style_.gap_px *= k;
  style_.goal_size_px *= k;
  style_.trail_width_px *= k;
  const worlds::Scenario& s = log_.scenario;
  const PlaneBox box = arena_box(s.arena);
  const ZeroSetSettings options = curve_options();

  // Obstacles: the physical body (if any) and the zero set of the boundary polynomial.
  for (const auto& o : s.obstacles) {
    const bool has_body = o.geometry.kind != worlds::ObstacleGeometry::Kind::None;
    if (has_body) bodies_.push_back(obstacle_body(o.geometry));
    for (const auto& line : zero_set(o.boundary.polynomial, box, options)) {
      r::Curve curve;
      curve.points_m = to_vec2(line.points);
      curve.closed = line.closed;
      curve.color = has_body ? style_.obstacle_zero_set : style_.workspace_bound;
      curve.width_px = has_body ? style_.obstacle_zero_set_width_px : style_.workspace_width_px;
      curve.dash_px = style_.dash_px;
      curve.gap_px = style_.gap_px;
      curves_.push_back(std::move(curve));
    }
  }
  for (const auto& w : s.segments) bodies_.push_back(obstacle_body(worlds::segment_geometry(w)));

  // Patrol curves (in each robot's own x, y, i.e. its position in the world) and goal points.
  for (const auto& spec : s.patrol) {
    std::vector<c::Polynomial> polys;
    for (const auto& p : spec.polynomials) polys.push_back(p.polynomial);
    const CommonZeroSet z = common_zero_set(polys, box, options);
    PatrolCurve pc;
    pc.robots = spec.robots;
    for (const auto& line : z.curves) {
      pc.lines.push_back(to_vec2(line.points));
      pc.closed.push_back(line.closed);
      r::Curve curve;
      curve.points_m = pc.lines.back();
      curve.closed = line.closed;
      curve.color = style_.patrol_curve;
      curve.width_px = style_.patrol_width_px;
      curves_.push_back(std::move(curve));
    }
    for (const auto& p : z.points) {
      pc.goals.push_back({p.x, p.y});
      for (std::size_t robot : spec.robots) {
        r::GoalMarker g;
        g.position_m = {p.x, p.y};
        g.style = r::GoalMarker::Style::Cross;
        g.size_px = style_.goal_size_px;
        g.robot = robot;
        goals_.push_back(g);
      }
    }
    patrol_.push_back(std::move(pc));
  }

  // Formation: robots whose variables occur together in a formation polynomial (x_i is variable 2(i-1)).
  std::set<std::pair<std::size_t, std::size_t>> pairs;
  for (const auto& f : s.formation) {
    std::set<std::size_t> robots;
    for (c::VarIndex v : f.polynomial.variables()) {
      if (v / 2 < log_.robot_count) robots.insert(v / 2);
    }
    for (auto a = robots.begin(); a != robots.end(); ++a) {
      for (auto b = std::next(a); b != robots.end(); ++b) pairs.insert({*a, *b});
    }
  }
  pairs_.assign(pairs.begin(), pairs.end());
}

double RunPictures::trail_s() const { return style_.trail_s >= 0.0 ? style_.trail_s : log_.scenario.snapshots.trail_s; }

r::Frame RunPictures::static_frame() const {
  const worlds::Arena& a = log_.scenario.arena;
  r::Frame f;
  f.view = {a.x_min_m, a.x_max_m, a.y_min_m, a.y_max_m};
  f.obstacles = bodies_;
  f.curves = curves_;
  f.goals = goals_;
  if (style_.crop) {
    // The robots' extent over the run, their bodies and collision circles included, plus 0.1 m.
    double pad = 0.1;
    for (const auto& robot : log_.scenario.robots) {
      pad = std::max(pad, 0.1 + std::max(robot.body.chassis_radius_m + robot.lookahead_m, robot.collision_radius_m));
    }
    r::WorldBounds b{1e300, -1e300, 1e300, -1e300};
    for (const engine::RobotSample& p : log_.samples) {
      for (const auto& [x, y] : {std::pair{p.x_m, p.y_m}, std::pair{p.axle_x_m, p.axle_y_m}}) {
        b.x_min_m = std::min(b.x_min_m, x - pad);
        b.x_max_m = std::max(b.x_max_m, x + pad);
        b.y_min_m = std::min(b.y_min_m, y - pad);
        b.y_max_m = std::max(b.y_max_m, y + pad);
      }
    }
    if (b.x_max_m > b.x_min_m && b.y_max_m > b.y_min_m) {
      f.view = b;
      std::vector<r::Curve> inside;
      for (const r::Curve& c : f.curves) {
        for (r::Curve& part : clipped(c, b)) inside.push_back(std::move(part));
      }
      f.curves = std::move(inside);
    }
  }
  return f;
}

r::RobotDrawing RunPictures::robot_drawing(std::size_t robot, const engine::RobotSample& pose) const {
  const worlds::ScenarioRobot& spec = log_.scenario.robots[robot];
  r::RobotDrawing d;
  d.position_m = {pose.axle_x_m, pose.axle_y_m};
  d.theta_rad = pose.theta_rad;
  d.body_radius_m = spec.body.chassis_radius_m;
  d.wheel_radius_m = spec.body.wheel_radius_m;
  d.axle_length_m = spec.body.axle_length_m;
  if (!spec.name.empty()) d.label = spec.name;
  d.accent_color = r::robot_color(robot);
  if (spec.lookahead_m > 0.0) d.lookahead_m = spec.lookahead_m;
  if (style_.collision_circles) d.collision_radius_m = spec.collision_radius_m;
  return d;
}

r::Trail RunPictures::trail(std::size_t robot, double from_s, double to_s) const {
  r::Trail t;
  t.robot = robot;
  t.width_px = style_.trail_width_px;
  const auto push = [&](double x, double y, bool force) {
    if (!force && !t.points_m.empty()) {
      const r::Vec2 last = t.points_m.back();
      if (std::hypot(x - last.x, y - last.y) < style_.trail_spacing_m) return;
    }
    t.points_m.push_back({x, y});
  };
  const engine::RobotSample first = log_.pose_at(robot, from_s);
  push(first.x_m, first.y_m, true);
  const auto begin = std::upper_bound(log_.times_s.begin(), log_.times_s.end(), from_s);
  const auto end = std::lower_bound(log_.times_s.begin(), log_.times_s.end(), to_s);
  for (auto it = begin; it < end; ++it) {
    const engine::RobotSample& s = log_.sample(static_cast<std::size_t>(it - log_.times_s.begin()), robot);
    push(s.x_m, s.y_m, false);
  }
  const engine::RobotSample last = log_.pose_at(robot, to_s);
  if (t.points_m.size() >= 2) {
    // Replace a too-close last point rather than skipping the true end.
    const r::Vec2 prev = t.points_m.back();
    if (std::hypot(last.x_m - prev.x, last.y_m - prev.y) < style_.trail_spacing_m) t.points_m.pop_back();
  }
  push(last.x_m, last.y_m, true);
  return t;
}

r::Frame RunPictures::snapshot(double t_s) const {
  const double t = log_.checked_time(t_s);
  r::Frame f = static_frame();
  const double trail_length = trail_s();
  const double from = trail_length > 0.0 ? std::max(log_.start_s(), t - trail_length) : log_.start_s();
  for (std::size_t i = 0; i < log_.robot_count; ++i) {
    f.robots.push_back(robot_drawing(i, log_.pose_at(i, t)));
    if (t > from) f.trails.push_back(trail(i, from, t));
  }
  if (style_.formation_links) {
    for (const auto& [a, b] : pairs_) {
      r::FormationLink link;
      link.robot_a = a;
      link.robot_b = b;
      const double k = std::clamp(style_.scale, 0.25, 8.0);
      link.width_px *= k;
      link.dash_px *= k;
      link.gap_px *= k;
      f.links.push_back(link);
    }
  }
  f.caption = controller_prefix(log_) + time_caption(t);
  add_legend(f, false);
  return f;
}

void RunPictures::add_legend(r::Frame& f, bool overview) const {
  if (!style_.legend) return;
  using Symbol = r::LegendItem::Symbol;
  const worlds::Arena& a = log_.scenario.arena;
  const double k = std::clamp(style_.scale, 0.25, 8.0);
  f.scale_bar_m = std::min(a.x_max_m - a.x_min_m, a.y_max_m - a.y_min_m) >= 1.0 ? 0.5 : 0.1;
  f.note = "arena x " + format_g(a.x_min_m) + " .. " + format_g(a.x_max_m) + " m, y " + format_g(a.y_min_m) + " .. " +
           format_g(a.y_max_m) + " m" + (style_.crop ? " (cropped to the robots)" : "");
  const std::size_t n = log_.robot_count;
  r::LegendItem robots{Symbol::Robot, n == 1 ? "robot 1" : "robots 1-" + std::to_string(n) + " (LED = number colour)"};
  robots.color = r::robot_color(0);
  f.legend.push_back(robots);
  {  // Always listed (also at t = 0, before any trail): video frames keep one layout.
    r::LegendItem trail{Symbol::Line, overview ? "path" : "trail"};
    trail.color = r::robot_color(0);
    trail.width_px = style_.trail_width_px;
    f.legend.push_back(trail);
  }
  if (overview) f.legend.push_back({Symbol::Ghost, "start pose"});
  bool patrol_line = false, goal = false;
  for (const auto& pc : patrol_) {
    patrol_line = patrol_line || !pc.lines.empty();
    goal = goal || !pc.goals.empty();
  }
  if (patrol_line) {
    r::LegendItem item{Symbol::Line, "patrol curve"};
    item.color = style_.patrol_curve;
    item.width_px = style_.patrol_width_px;
    f.legend.push_back(item);
  }
  if (goal) {
    r::LegendItem item{Symbol::Cross, "goal point"};
    item.color = r::robot_color(0);
    f.legend.push_back(item);
  }
  bool body = !bodies_.empty(), bound = false, zero_set = false;
  for (const auto& c : curves_) {
    bound = bound || (c.dash_px > 0.0 && c.color == style_.workspace_bound);
    zero_set = zero_set || (c.dash_px > 0.0 && c.color == style_.obstacle_zero_set);
  }
  if (body) {
    r::LegendItem item{Symbol::Patch, "obstacle"};
    item.color = r::Color::rgb8(90, 90, 90);
    f.legend.push_back(item);
  }
  const auto dashed = [&f, k](const char* name, r::Color color, double width_px) {
    r::LegendItem item{Symbol::Line, name};
    item.color = color;
    item.width_px = width_px;
    item.dash_px = 6.0 * k;
    item.gap_px = 4.0 * k;
    f.legend.push_back(item);
  };
  if (zero_set) dashed("obstacle boundary (zero set)", style_.obstacle_zero_set, style_.obstacle_zero_set_width_px);
  if (bound) dashed("workspace bound (zero set)", style_.workspace_bound, style_.workspace_width_px);
  if (style_.collision_circles) {
    r::LegendItem item{Symbol::Circle, "collision radius around P"};
    item.color = r::robot_color(0).with_alpha(0.7F);
    f.legend.push_back(item);
  }
  if (style_.formation_links && !pairs_.empty()) {
    r::LegendItem item{Symbol::Line, "formation link"};
    item.color = r::Color::rgb8(110, 110, 110);
    item.width_px = 1.5 * k;
    item.dash_px = 6.0 * k;
    item.gap_px = 4.0 * k;
    f.legend.push_back(item);
  }
}

r::Frame RunPictures::overview() const {
  r::Frame f = snapshot(log_.end_s());
  f.trails.clear();
  for (std::size_t i = 0; i < log_.robot_count; ++i) {
    if (log_.end_s() > log_.start_s()) f.trails.push_back(trail(i, log_.start_s(), log_.end_s()));
  }
  for (std::size_t i = 0; i < log_.robot_count; ++i) {
    r::RobotDrawing ghost = robot_drawing(i, log_.sample(0, i));
    ghost.ghost = true;
    ghost.label = "";
    ghost.collision_radius_m.reset();
    f.robots.push_back(ghost);
  }
  f.caption = controller_prefix(log_) + "t = " + time_text(log_.start_s()) + " .. " + time_text(log_.end_s()) + " s";
  f.legend.clear();
  add_legend(f, true);
  return f;
}

// ---------------------------------------------------------------------------------------------

int snapshot_decimals(const std::vector<double>& times_s) {
  int decimals = 2;
  for (double t : times_s) decimals = std::max(decimals, time_decimals(t));
  return decimals;
}

std::string snapshot_file_name(double t_s, double last_s, int decimals) {
  const double widest = std::max({std::abs(t_s), std::abs(last_s), 1.0});
  const int integer_digits = std::max(3, static_cast<int>(std::floor(std::log10(widest))) + 1);
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "t_%0*.*f.png", integer_digits + 1 + decimals, decimals, t_s);
  return buffer;
}

std::string frame_file_name(std::size_t index) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%06zu.png", index);
  return buffer;
}

std::string controller_prefix(const engine::RunFolderContents& log) {
  const std::string controller = engine::controller_label(log);
  if (log.scenario.name.empty()) return controller + " \u00b7 ";
  return log.scenario.name + " \u00b7 " + controller + " \u00b7 ";
}

std::string time_caption(double t_s) { return "t = " + time_text(t_s) + " s"; }

std::vector<double> video_times(const engine::RunFolderContents& log, double fps) {
  if (!std::isfinite(fps) || !(fps > 0.0) || fps > 1000.0) {
    throw PictureInputError("invalid frame rate " + format_g(fps) + ": it must be in (0, 1000] frames per second");
  }
  const double span = log.end_s() - log.start_s();
  const auto count = static_cast<std::size_t>(std::floor(span * fps + 1e-9));
  std::vector<double> times;
  times.reserve(count + 1);
  for (std::size_t k = 0; k <= count; ++k) {
    times.push_back(std::min(log.end_s(), log.start_s() + static_cast<double>(k) / fps));
  }
  return times;
}

r::ImageSize parse_image_size(std::string_view text) {
  const std::size_t x = text.find_first_of("xX");
  auto side = [](std::string_view part, int& out) {
    if (part.empty() || part.size() > 9) return false;
    const auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), out);
    return ec == std::errc{} && ptr == part.data() + part.size();
  };
  r::ImageSize size{0, 0};
  if (x == std::string_view::npos || !side(text.substr(0, x), size.width) || !side(text.substr(x + 1), size.height)) {
    throw PictureInputError("invalid size '" + std::string(text) + "': expected WIDTHxHEIGHT in pixels, e.g. 1280x800");
  }
  if (size.width < 1 || size.height < 1 || size.width > r::max_image_side_px || size.height > r::max_image_side_px) {
    throw PictureInputError("invalid size '" + std::string(text) + "': width and height must be between 1 and " +
                            std::to_string(r::max_image_side_px) + " px");
  }
  return size;
}

void prepare_output_folder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec && common::is_storage_failure(ec.value())) throw common::OutputError("create", dir, ec.value());
  if (ec) throw PictureInputError("cannot write into " + dir.string() + ": " + ec.message());
  if (!fs::is_directory(dir, ec)) throw PictureInputError("cannot write into " + dir.string() + ": not a folder");
  // Told now, before any drawing, when nothing can be written there.
  const fs::path probe = dir / ".hybridnav-write-test";
  try {
    common::OutputFile(probe).close(false);
  } catch (const common::OutputError& e) {
    if (common::is_storage_failure(e.error_number())) throw;
    throw PictureInputError("cannot write into " + dir.string() + ": " + std::strerror(e.error_number()));
  }
  fs::remove(probe, ec);
}

std::vector<fs::path> write_snapshots(const RunPictures& pictures, r::FrameRenderer& renderer,
                                      const std::vector<double>& times_s, const fs::path& out_dir) {
  // Check every time before writing anything.
  std::vector<double> times;
  for (double t : times_s) times.push_back(pictures.log().checked_time(t));
  const fs::path dir = out_dir / "snapshots";
  prepare_output_folder(dir);
  std::vector<fs::path> written;
  r::Image image;
  const int decimals = snapshot_decimals(times);
  for (double t : times) {
    const fs::path path = dir / snapshot_file_name(t, pictures.log().end_s(), decimals);
    renderer.render_into(pictures.snapshot(t), image);
    r::write_png(path.string(), image);
    written.push_back(path);
  }
  return written;
}

fs::path write_overview(const RunPictures& pictures, r::FrameRenderer& renderer, const fs::path& out_dir) {
  prepare_output_folder(out_dir);
  const fs::path path = out_dir / "overview.png";
  r::write_png(path.string(), renderer.render(pictures.overview()));
  return path;
}

std::size_t write_frames(const RunPictures& pictures, r::FrameRenderer& renderer, double fps, const fs::path& out_dir,
                         const FrameProgress& progress) {
  const std::vector<double> times = video_times(pictures.log(), fps);
  const fs::path dir = out_dir / "frames";
  prepare_output_folder(dir);
  // Frames of an earlier, longer sequence would end up in the video: remove them.
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() == 10 && name.ends_with(".png") &&
        std::all_of(name.begin(), name.begin() + 6, [](char ch) { return ch >= '0' && ch <= '9'; })) {
      fs::remove(entry.path(), ec);
    }
  }
  // Frame k is encoded and written on a second thread while frame k + 1 is built and rendered.
  std::array<r::Image, 2> images;
  std::future<void> pending;
  for (std::size_t k = 0; k < times.size(); ++k) {
    r::Image& image = images[k % 2];
    renderer.render_into(pictures.snapshot(times[k]), image);
    if (pending.valid()) pending.get();  // rethrows a write failure of frame k - 1
    if (progress && k > 0) progress(k, times.size());
    pending = std::async(std::launch::async,
                         [&image, path = (dir / frame_file_name(k)).string()]() { r::write_png(path, image); });
  }
  if (pending.valid()) pending.get();
  if (progress) progress(times.size(), times.size());
  return times.size();
}

std::vector<fs::path> write_run_snapshots(const fs::path& run_dir) {
  engine::RunFolderContents log = engine::read_run_folder(run_dir);
  std::vector<double> times;
  for (double t : log.scenario.snapshots.times_s) {
    if (log.covers(t)) times.push_back(t);
  }
  if (times.empty()) return {};
  const r::ImageSize size{log.scenario.snapshots.width_px, log.scenario.snapshots.height_px};
  r::FrameRenderer renderer(size);
  const RunPictures pictures(std::move(log));
  return write_snapshots(pictures, renderer, times, run_dir);
}

}  // namespace hybridnav::pictures
