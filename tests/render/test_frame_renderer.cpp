#include "render/frame_renderer.hpp"
#include "render/palette.hpp"
#include "render/png_file.hpp"

#include "render_test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>
#include <stdexcept>
#include <vector>

using namespace hybridnav::render;
using namespace hybridnav::render::test;

namespace {

const WorldBounds arena{-1.6, 1.6, -1.0, 1.0};

// Pixel index containing a continuous pixel coordinate.
int ipx(double v) { return static_cast<int>(std::floor(v)); }

Frame frame_with_robot(Vec2 position_m, double theta_rad) {
  Frame frame;
  frame.view = arena;
  RobotDrawing robot;
  robot.position_m = position_m;
  robot.theta_rad = theta_rad;
  frame.robots.push_back(robot);
  return frame;
}

// A frame using every feature, for determinism and smoke tests.
Frame busy_frame() {
  Frame frame;
  frame.view = arena;
  ObstacleBody box;
  box.center_m = {0.0, 0.6};
  box.size_x_m = 0.5;
  box.size_y_m = 0.2;
  box.yaw_rad = 0.3;
  frame.obstacles.push_back(box);
  ObstacleBody disc;
  disc.shape = ObstacleBody::Shape::Disc;
  disc.center_m = {-1.0, -0.6};
  disc.radius_m = 0.15;
  frame.obstacles.push_back(disc);
  ObstacleBody ellipse;
  ellipse.shape = ObstacleBody::Shape::Ellipse;
  ellipse.center_m = {1.0, -0.6};
  ellipse.radius_x_m = 0.2;
  ellipse.radius_y_m = 0.1;
  ellipse.yaw_rad = -0.4;
  frame.obstacles.push_back(ellipse);
  ObstacleBody polygon;
  polygon.shape = ObstacleBody::Shape::Polygon;
  polygon.polygon_m = {{1.2, 0.4}, {1.5, 0.4}, {1.5, 0.8}, {1.4, 0.8}, {1.4, 0.5}, {1.2, 0.5}};
  frame.obstacles.push_back(polygon);
  Curve lemniscate;
  for (int i = 0; i < 300; ++i) {
    const double t = 2.0 * std::numbers::pi * i / 300.0;
    const double s = std::sin(t);
    lemniscate.points_m.push_back({1.2 * std::cos(t) / (1 + s * s), 1.2 * s * std::cos(t) / (1 + s * s)});
  }
  lemniscate.closed = true;
  frame.curves.push_back(lemniscate);
  for (int k = 0; k < 4; ++k) {
    RobotDrawing robot;
    robot.position_m = {-1.2 + 0.8 * k, 0.1 * k - 0.2};
    robot.theta_rad = 0.5 * k;
    robot.lookahead_m = 0.05;
    robot.collision_radius_m = 0.12;
    robot.ghost = k == 3;
    frame.robots.push_back(robot);
    Trail trail;
    trail.robot = static_cast<std::size_t>(k);
    for (int i = 0; i < 50; ++i)
      trail.points_m.push_back(robot.position_m - Vec2{0.01 * i, 0.004 * i * std::sin(0.2 * i)});
    frame.trails.push_back(trail);
  }
  frame.links.push_back({0, 1});
  frame.links.push_back({1, 2, false});
  frame.goals.push_back({{0.5, 0.5}, GoalMarker::Style::Cross, 14.0, std::nullopt, std::nullopt});
  frame.goals.push_back({{0.7, 0.5}, GoalMarker::Style::Target, 14.0, std::nullopt, 1});
  frame.goals.push_back({{0.9, 0.5}, GoalMarker::Style::Dot, 10.0, colors::dark_gray, std::nullopt});
  frame.labels.push_back({{0.0, -0.8}, "free label \u03B8"});
  frame.caption = "t = 10.0 s";
  return frame;
}

std::vector<unsigned char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("a robot shows its body colour where the ViewTransform predicts", "[render][frame]") {
  FrameRenderer renderer({1280, 800});
  const Vec2 position{0.4, -0.3};
  const double theta = 0.7;
  const Frame frame = frame_with_robot(position, theta);
  const Image image = renderer.render(frame);
  const ViewTransform view = renderer.view_transform(arena);
  const Color orange = colors::robotarium_orange;
  const int r = to_byte(orange.r);
  const int g = to_byte(orange.g);
  const int b = to_byte(orange.b);

  const Vec2 c = view.to_pixel(position);
  CHECK(pixel_near(image, ipx(c.x), ipx(c.y), r, g, b, 3));
  const RobotDrawing& robot = frame.robots[0];
  // Body points clear of wheels, LED and heading marker, given in the robot frame (x forward, y left).
  auto at = [&](double forward_m, double left_m) {
    return view.to_pixel(position + rotated(Vec2{forward_m, left_m}, theta));
  };
  const double rb = robot.body_radius_m;
  for (const Vec2 p : {at(0.0, 0.45 * rb), at(0.0, -0.45 * rb), at(-0.6 * rb, 0.6 * rb), at(-0.6 * rb, -0.6 * rb)}) {
    CHECK(pixel_near(image, ipx(p.x), ipx(p.y), r, g, b, 3));
  }
  // The heading marker is dark and in front (not behind); the wheels are dark on both sides.
  const Vec2 front = at(0.6 * rb, 0.0);
  CHECK(pixel_dark(image, ipx(front.x), ipx(front.y)));
  const Vec2 back = at(-0.75 * rb, 0.0);
  CHECK_FALSE(pixel_dark(image, ipx(back.x), ipx(back.y)));
  for (const double side : {1.0, -1.0}) {
    const Vec2 wheel = at(0.0, side * 0.5 * robot.axle_length_m);
    CHECK(pixel_dark(image, ipx(wheel.x), ipx(wheel.y)));
  }
  // The body is 0.11 m across, to scale: white just outside it, sideways.
  const Vec2 outside = at(-0.85 * rb, 0.85 * rb);
  CHECK(pixel_white(image, ipx(outside.x), ipx(outside.y)));
  CHECK(view.to_pixels(2.0 * rb) == Approx(0.11 * 384.0));
  // Background is white away from the robot.
  CHECK(pixel_white(image, 300, 600));
  CHECK(pixel_white(image, 640, 400));
}

TEST_CASE("the black border runs along the arena edge, white on both sides", "[render][frame]") {
  FrameRenderer renderer({1280, 800});
  Frame frame;
  frame.view = arena;
  const Image image = renderer.render(frame);
  const PixelRect r = renderer.view_transform(arena).arena_rect();
  const int mid_x = 640;
  const int mid_y = 400;
  CHECK(pixel_dark(image, mid_x, ipx(r.top), 60));
  CHECK(pixel_dark(image, mid_x, ipx(r.bottom), 60));
  CHECK(pixel_dark(image, ipx(r.left), mid_y, 60));
  CHECK(pixel_dark(image, ipx(r.right), mid_y, 60));
  for (const int d : {-6, 6}) {
    CHECK(pixel_white(image, mid_x, ipx(r.top) + d));
    CHECK(pixel_white(image, mid_x, ipx(r.bottom) + d));
    CHECK(pixel_white(image, ipx(r.left) + d, mid_y));
    CHECK(pixel_white(image, ipx(r.right) + d, mid_y));
  }
  CHECK(pixel_white(image, 2, 2));
  CHECK(pixel_white(image, 1277, 797));
}

TEST_CASE("a taller image letterboxes the arena on white", "[render][frame]") {
  FrameRenderer renderer({1280, 1000});
  Frame frame;
  frame.view = arena;
  const Image image = renderer.render(frame);
  const PixelRect r = renderer.view_transform(arena).arena_rect();
  CHECK(r.top == Approx(500.0 - 0.5 * 2.0 * (1248.0 / 3.2)));  // width-limited, centred
  for (int x = 0; x < 1280; x += 7) REQUIRE(pixel_white(image, x, ipx(r.top) - 20));
  CHECK(pixel_dark(image, 640, ipx(r.top), 60));
}

TEST_CASE("a circle polyline is drawn within 2 px of the true circle and covers it", "[render][frame][curve]") {
  FrameRenderer renderer({1280, 800});
  Frame frame;
  frame.view = arena;
  const Vec2 center_m{0.3, 0.1};
  const double radius_m = 0.7;
  Curve circle;
  for (int i = 0; i < 720; ++i) {
    const double t = 2.0 * std::numbers::pi * i / 720.0;
    circle.points_m.push_back(center_m + radius_m * unit_vector(t));
  }
  circle.closed = true;
  circle.color = Color::rgb8(255, 0, 0);
  circle.width_px = 2.0;
  frame.curves.push_back(circle);
  const Image image = renderer.render(frame);
  const ViewTransform view = renderer.view_transform(arena);
  const Vec2 c = view.to_pixel(center_m);
  const double radius_px = view.to_pixels(radius_m);

  auto is_red = [&](int x, int y) {
    const std::uint8_t* p = image.pixel(x, y);
    return p[0] > 200 && p[1] < 90 && p[2] < 90;
  };
  int red = 0;
  double worst = 0.0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (!is_red(x, y)) continue;
      ++red;
      const double d = std::hypot(x + 0.5 - c.x, y + 0.5 - c.y);
      worst = std::max(worst, std::abs(d - radius_px));
    }
  }
  INFO("red pixels: " << red << ", worst distance from the circle: " << worst << " px");
  CHECK(red > static_cast<int>(2.0 * std::numbers::pi * radius_px));  // a 2 px wide ring
  CHECK(worst <= 2.0);
  int covered = 0;
  for (int deg = 0; deg < 360; ++deg) {
    const double t = deg * std::numbers::pi / 180.0;
    const int x = ipx(c.x + radius_px * std::cos(t));
    const int y = ipx(c.y - radius_px * std::sin(t));
    bool hit = false;
    for (int dy = -1; dy <= 1 && !hit; ++dy) {
      for (int dx = -1; dx <= 1 && !hit; ++dx) hit = is_red(x + dx, y + dy);
    }
    covered += hit ? 1 : 0;
  }
  CHECK(covered >= 350);
}

TEST_CASE("trails are drawn below robots, in the robot's colour", "[render][frame]") {
  FrameRenderer renderer({1280, 800});
  Frame frame = frame_with_robot({0.0, 0.0}, 0.0);
  Trail trail;
  trail.robot = 0;
  trail.width_px = 6.0;
  trail.points_m = {{-1.0, 0.0}, {1.0, 0.0}};  // passes right under the robot, along its heading
  frame.trails.push_back(trail);
  frame.robots[0].theta_rad = std::numbers::pi / 2.0;  // heading up: the trail crosses the body sideways
  const Image image = renderer.render(frame);
  const ViewTransform view = renderer.view_transform(arena);
  const Vec2 c = view.to_pixel({0.0, 0.0});
  const Color orange = colors::robotarium_orange;
  CHECK(pixel_near(image, ipx(c.x), ipx(c.y), to_byte(orange.r), to_byte(orange.g), to_byte(orange.b), 3));
  const Vec2 on_trail = view.to_pixel({-0.5, 0.0});
  const Color accent = robot_color(0);
  CHECK(
      pixel_near(image, ipx(on_trail.x), ipx(on_trail.y), to_byte(accent.r), to_byte(accent.g), to_byte(accent.b), 3));
}

TEST_CASE("ghost robots are faded", "[render][frame]") {
  FrameRenderer renderer({640, 400});
  Frame frame = frame_with_robot({0.0, 0.0}, 0.0);
  frame.robots[0].ghost = true;
  const Image image = renderer.render(frame);
  const Vec2 c = renderer.view_transform(arena).to_pixel({0.0, 0.0});
  const std::uint8_t* p = image.pixel(ipx(c.x), ipx(c.y));
  // Lighter than the orange body in every channel, still orange-ish (red > blue), not white.
  CHECK(p[0] >= to_byte(colors::robotarium_orange.r));
  CHECK(p[1] > to_byte(colors::robotarium_orange.g) + 40);
  CHECK(p[2] > to_byte(colors::robotarium_orange.b) + 80);
  CHECK(p[0] > p[2] + 20);
}

TEST_CASE("the same frame gives identical PNG bytes", "[render][frame][determinism]") {
  ScratchDir dir;
  const Frame frame = busy_frame();
  FrameRenderer renderer({1280, 800});
  write_png(dir.file("a.png"), renderer.render(frame));
  write_png(dir.file("b.png"), renderer.render(frame));
  FrameRenderer fresh({1280, 800});
  write_png(dir.file("c.png"), fresh.render(frame));
  const auto a = file_bytes(dir.file("a.png"));
  REQUIRE(a.size() > 1000);
  CHECK(a == file_bytes(dir.file("b.png")));
  CHECK(a == file_bytes(dir.file("c.png")));
  // ...and a different frame gives different bytes.
  Frame moved = frame;
  moved.robots[0].position_m.x += 0.01;
  write_png(dir.file("d.png"), renderer.render(moved));
  CHECK(a != file_bytes(dir.file("d.png")));
}

TEST_CASE("requested sizes come out, in the image and in the PNG header", "[render][frame][png]") {
  ScratchDir dir;
  const Frame frame = busy_frame();
  for (const ImageSize size : {ImageSize{1280, 800}, ImageSize{640, 400}, ImageSize{333, 211}}) {
    FrameRenderer renderer(size);
    const Image image = renderer.render(frame);
    CHECK(image.width == size.width);
    CHECK(image.height == size.height);
    const std::string path = dir.file("size-" + std::to_string(size.width) + ".png");
    write_png(path, image);
    const Image back = read_png(path);  // libpng decode
    CHECK(back.width == size.width);
    CHECK(back.height == size.height);
    CHECK(back.rgba == image.rgba);
  }
}

TEST_CASE("bad sizes and bad output paths give messages, not crashes", "[render][frame][errors]") {
  CHECK_THROWS_AS(FrameRenderer({0, 800}), std::invalid_argument);
  CHECK_THROWS_WITH(FrameRenderer({0, 800}), Catch::Contains("0x800"));
  CHECK_THROWS_WITH(FrameRenderer({1280, -5}), Catch::Contains("1280x-5"));
  CHECK_THROWS_WITH(FrameRenderer({20000, 800}), Catch::Contains("between 1 and 16384"));
  FrameRenderer renderer({320, 200});
  const Image image = renderer.render(busy_frame());
  CHECK_THROWS_WITH(write_png("/nonexistent-hybridnav-output/frames/f0001.png", image),
                    "cannot write /nonexistent-hybridnav-output/frames/f0001.png: No such file or directory (ENOENT)");
  Frame bad_link = busy_frame();
  bad_link.links.push_back({0, 9});
  CHECK_THROWS_WITH(renderer.render(bad_link), Catch::Contains("robot 9 does not exist"));
  Frame bad_view;
  bad_view.view = {1.0, -1.0, 0.0, 1.0};
  CHECK_THROWS_AS(renderer.render(bad_view), std::invalid_argument);
  FrameStyle no_font;
  no_font.fonts.regular = "/nonexistent/hybridnav/Missing.ttf";
  CHECK_THROWS_WITH(FrameRenderer({320, 200}, no_font),
                    Catch::Contains("cannot load font /nonexistent/hybridnav/Missing.ttf"));
  // The renderer still works after the failures.
  CHECK(renderer.render(busy_frame()).rgba == image.rgba);
}

TEST_CASE("the caption produces dark text pixels in its corner", "[render][frame][text]") {
  FrameRenderer renderer({1280, 800});
  const PixelRect r = renderer.view_transform(arena).arena_rect();
  // Caption region: inside the border, top-left corner, 260 x 50 px.
  const int x0 = ipx(r.left) + 4;
  const int y0 = ipx(r.top) + 4;
  Frame frame;
  frame.view = arena;
  CHECK(count_dark(renderer.render(frame), x0, y0, x0 + 260, y0 + 50) == 0);
  frame.caption = "t = 10.0 s";
  const Image with_caption = renderer.render(frame);
  const int dark = count_dark(with_caption, x0, y0, x0 + 260, y0 + 50);
  INFO("dark caption pixels: " << dark);
  CHECK(dark > 80);
  CHECK(count_dark(with_caption, x0 + 300, y0, x0 + 560, y0 + 50) == 0);
  // Another corner.
  frame.caption_corner = Corner::BottomRight;
  const Image bottom_right = renderer.render(frame);
  CHECK(count_dark(bottom_right, x0, y0, x0 + 260, y0 + 50) == 0);
  CHECK(count_dark(bottom_right, ipx(r.right) - 264, ipx(r.bottom) - 54, ipx(r.right) - 4, ipx(r.bottom) - 4) > 80);
}

TEST_CASE("robot labels and free labels are drawn as text", "[render][frame][text]") {
  FrameRenderer renderer({1280, 800});
  const ViewTransform view = renderer.view_transform(arena);
  Frame frame = frame_with_robot({0.0, 0.0}, 0.0);
  frame.robots[0].label = "";
  const Image unlabeled = renderer.render(frame);
  frame.robots[0].label = "12";
  const Image labeled = renderer.render(frame);
  const Vec2 c = view.to_pixel({0.0, 0.0});
  // Up-right of the body; count pixels that differ from the unlabeled picture.
  int changed = 0;
  for (int y = ipx(c.y) - 50; y < ipx(c.y); ++y) {
    for (int x = ipx(c.x); x < ipx(c.x) + 60; ++x) {
      if (!pixel_near(labeled, x, y, unlabeled.pixel(x, y)[0], unlabeled.pixel(x, y)[1], unlabeled.pixel(x, y)[2], 0)) {
        ++changed;
      }
    }
  }
  CHECK(changed > 40);
  Frame text;
  text.view = arena;
  text.labels.push_back({{-1.0, 0.5}, "goal A", 18.0});
  const Image with_text = renderer.render(text);
  const Vec2 t = view.to_pixel({-1.0, 0.5});
  CHECK(count_dark(with_text, ipx(t.x) - 40, ipx(t.y) - 12, ipx(t.x) + 40, ipx(t.y) + 12) > 40);
}

TEST_CASE("a reused renderer draws every frame as a fresh one does, in any order", "[render][frame]") {
  // 30 frames through one renderer into one image (as a video does) against a second renderer
  // drawing them backwards: nothing of a frame may leak into the next.
  FrameRenderer renderer({320, 200});
  std::vector<Frame> frames;
  for (int i = 0; i < 30; ++i) {
    Frame frame = busy_frame();
    frame.caption = "t = " + std::to_string(i) + ".0 s";
    frame.robots[0].position_m.x = -1.0 + 0.05 * i;
    if (i % 3 == 0) frame.curves.clear();  // some frames have less to draw than the one before
    if (i % 4 == 1) frame.trails.clear();
    frames.push_back(frame);
  }
  Image image;
  std::vector<Image> forward;
  for (const Frame& frame : frames) {
    renderer.render_into(frame, image);
    REQUIRE(image.size() == ImageSize{320, 200});
    forward.push_back(image);
  }
  FrameRenderer backward_renderer({320, 200});
  for (std::size_t i = frames.size(); i-- > 0;) {
    CAPTURE(i);
    CHECK(backward_renderer.render(frames[i]).rgba == forward[i].rgba);
    if (i + 1 < frames.size()) CHECK(forward[i].rgba != forward[i + 1].rgba);  // each frame is new
  }

  // A lone robot moving 0.3 m per frame through one renderer (large enough to see its body): its
  // body colour where it is now, white where it was.
  FrameRenderer large({1280, 800});
  const ViewTransform view = large.view_transform(arena);
  const Color orange = colors::robotarium_orange;
  const double rb = RobotDrawing{}.body_radius_m;
  Vec2 previous{};
  for (int i = 0; i < 6; ++i) {
    CAPTURE(i);
    const Vec2 position{-0.75 + 0.3 * i, 0.2};
    large.render_into(frame_with_robot(position, 0.0), image);
    // The centre and a point beside it, clear of the wheels, LED and heading marker (as in the
    // first test).
    for (const Vec2 p : {view.to_pixel(position), view.to_pixel(position + Vec2{0.0, 0.45 * rb})}) {
      CHECK(pixel_near(image, ipx(p.x), ipx(p.y), to_byte(orange.r), to_byte(orange.g), to_byte(orange.b), 3));
    }
    if (i > 0) {
      const Vec2 before = view.to_pixel(previous);
      CHECK(pixel_white(image, ipx(before.x), ipx(before.y)));
    }
    previous = position;
  }
}

TEST_CASE("the legend band sits below the arena with a scale bar of the right length", "[render][frame][legend]") {
  FrameRenderer renderer({1280, 800});
  Frame frame = frame_with_robot({0.0, 0.0}, 0.0);
  frame.caption = "scenario \u00b7 hybrid \u00b7 t = 1.0 s";
  frame.scale_bar_m = 0.5;
  frame.note = "arena x -1.6 .. 1.6 m, y -1 .. 1 m";
  LegendItem robot{LegendItem::Symbol::Robot, "robots"};
  LegendItem curve{LegendItem::Symbol::Line, "patrol curve"};
  curve.color = Color::rgb8(0, 160, 0);
  frame.legend = {robot, curve};
  const Image image = renderer.render(frame);
  const ViewTransform view = renderer.view_transform(frame);
  const PixelRect a = view.arena_rect();
  // Room was made: the arena is shorter than without the band and keeps its aspect ratio.
  CHECK(a.bottom < 800 - 40);
  CHECK(a.width() / a.height() == Approx(1.6).epsilon(1e-9));
  // Inside the arena only the robot is drawn: the band's curve sample lies below it.
  int green_in_arena = 0, green_below = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (!pixel_near(image, x, y, 0, 160, 0, 30)) continue;
      (y < a.bottom + 1 ? green_in_arena : green_below) += 1;
    }
  }
  CHECK(green_in_arena == 0);
  CHECK(green_below > 20);
  // The scale bar: the longest black horizontal run below the arena is 0.5 m long.
  int longest = 0;
  for (int y = ipx(a.bottom) + 4; y < image.height; ++y) {
    int run = 0;
    for (int x = image.width / 2; x < image.width; ++x) {
      run = pixel_dark(image, x, y, 60) ? run + 1 : 0;
      longest = std::max(longest, run);
    }
  }
  CHECK(std::abs(longest - view.to_pixels(0.5)) <= 2.0);
  // Same frame, same bytes.
  const Image again = renderer.render(frame);
  CHECK(again.rgba == image.rgba);
}

TEST_CASE("at 640x400 the scale bar leaves the caption clear and the band keeps to a fifth of the height",
          "[render][frame][legend]") {
  FrameRenderer renderer({640, 400});
  Frame frame = frame_with_robot({0.0, 0.0}, 0.0);
  frame.caption = "experiment3 \u00b7 hybrid \u00b7 t = 0.0 .. 20.031 s";
  frame.scale_bar_m = 0.5;
  frame.note = "arena x -1.6 .. 1.6 m, y -1 .. 1 m";
  for (const char* text : {"path", "goal", "link"}) {
    frame.legend.push_back(LegendItem{LegendItem::Symbol::Line, text});
  }
  const Image image = renderer.render(frame);
  const PixelRect a = renderer.view_transform(frame).arena_rect();
  CHECK(image.height - a.bottom <= 0.2 * image.height + FrameStyle{}.margin_px);
  // The scale bar: the longest dark horizontal run below the arena.
  int bar_y = -1, bar_x0 = 0, longest = 0;
  for (int y = ipx(a.bottom) + 4; y < image.height; ++y) {
    int run = 0;
    for (int x = 0; x < image.width; ++x) {
      run = pixel_dark(image, x, y, 60) ? run + 1 : 0;
      if (run > longest) {
        longest = run;
        bar_y = y;
        bar_x0 = x - run + 1;
      }
    }
  }
  REQUIRE(bar_y > 0);
  CHECK(longest > 40);
  // Nothing dark in the 12 px left of the bar over its height: the caption does not run under it.
  int dark_beside = 0;
  for (int y = bar_y - 7; y <= bar_y + 7; ++y) {
    for (int x = bar_x0 - 12; x < bar_x0 - 1; ++x) dark_beside += pixel_dark(image, x, y, 60) ? 1 : 0;
  }
  CHECK(dark_beside == 0);
}
