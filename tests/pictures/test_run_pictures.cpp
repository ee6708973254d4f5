// Pictures of runs, in process: reading run folders, interpolation, what a frame holds, and
// pixels checked against the world through render::ViewTransform.

#include "engine/run_folder_contents.hpp"
#include "pictures/run_pictures.hpp"
#include "pictures/zero_set.hpp"
#include "render/frame_renderer.hpp"
#include "render/palette.hpp"
#include "render/png_file.hpp"
#include "worlds/scenario_loader.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

namespace fs = std::filesystem;
namespace r = hybridnav::render;
using namespace hybridnav::pictures;
using hybridnav::engine::interpolate_angle;
using hybridnav::engine::read_run_folder;
using hybridnav::engine::RobotSample;
using hybridnav::engine::RunFolderContents;
using hybridnav::engine::RunFolderError;

namespace {

fs::path pictures_root() { return fs::temp_directory_path() / ("hybridnav-test-pictures-" + std::to_string(getpid())); }

// Removes this process's temporary folders when the tests end.
struct RemoveAtExit {
  ~RemoveAtExit() {
    std::error_code ec;
    fs::remove_all(pictures_root(), ec);
  }
} remove_at_exit;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = pictures_root() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// Two robots: robot 1 patrols the circle x^2 + y^2 = 1/4, robot 2 has the goal (-1, -0.5); a disc
// obstacle; robot 1 and 2 tied by a formation polynomial.
const char* kScenario = R"(version: 1
name: synthetic
arena: {x_min_m: -1.6, x_max_m: 1.6, y_min_m: -1.0, y_max_m: 1.0}
robots:
  - {x_m: 1.2, y_m: 0.6, theta_rad: 0}
  - {x_m: -1.2, y_m: 0.7, theta_rad: 1.0, lookahead_m: 0.05}
patrol:
  - {robots: [1], polynomials: ["x^2 + y^2 - 1/4"]}
  - {robots: [2], polynomials: ["x + 1", "y + 0.5"]}
formation:
  - "(x1 - x2)^2 + (y1 - y2)^2 - 4"
obstacles:
  - {name: block, boundary: "(x - 0.9)^2 + (y + 0.6)^2 - 0.04", geometry: {type: disc, center_m: [0.9, -0.6], radius_m: 0.1}}
timing: {duration_s: 2}
snapshots: {times_s: [0, 1, 2]}
)";

// Robot 1 moves from (1.2, 0.6) to (1.0, 0.6) to (1.0, 0.4); robot 2 turns across +-pi.
const char* kTrajectory =
    "t_s,robot,x_m,y_m,theta_rad,v_mps,omega_radps\n"
    "0,1,1.2,0.6,0,0,0\n"
    "0,2,-1.2,0.7,3.1,0,0\n"
    "1,1,1,0.6,3.141592653589793,0,0\n"
    "1,2,-1.2,0.7,-3.1,0,0\n"
    "2,1,1,0.4,-1.5707963267948966,0,0\n"
    "2,2,-1.2,0.7,-3.1,0,0\n";

fs::path synthetic_run(const std::string& name, const std::string& trajectory = kTrajectory) {
  const fs::path dir = fresh_dir(name);
  write_text(dir / "scenario.yaml", kScenario);
  write_text(dir / "trajectory.csv", trajectory);
  return dir;
}

std::string error_of(const fs::path& dir) {
  try {
    read_run_folder(dir);
  } catch (const RunFolderError& e) {
    return e.what();
  }
  return "(no error)";
}

r::FrameRenderer& shared_renderer() {
  static r::FrameRenderer renderer({1280, 800});
  return renderer;
}

struct Rgb {
  int r, g, b;
};
Rgb pixel(const r::Image& image, r::Vec2 px) {
  const std::uint8_t* p = image.pixel(static_cast<int>(std::floor(px.x)), static_cast<int>(std::floor(px.y)));
  return {p[0], p[1], p[2]};
}
bool near_color(Rgb a, r::Color c, int tol) {
  return std::abs(a.r - r::to_byte(c.r)) <= tol && std::abs(a.g - r::to_byte(c.g)) <= tol &&
         std::abs(a.b - r::to_byte(c.b)) <= tol;
}

}  // namespace

TEST_CASE("run log: reading a run folder", "[pictures]") {
  const RunFolderContents log = read_run_folder(synthetic_run("read"));
  REQUIRE(log.robot_count == 2);
  REQUIRE(log.times_s == std::vector<double>{0.0, 1.0, 2.0});
  CHECK_FALSE(log.logged_axle);
  CHECK(log.notes.empty());
  // Axle centre = P - L (cos theta, sin theta), L from the scenario (0.1 default, 0.05 for robot 2).
  CHECK(log.sample(0, 0).axle_x_m == Approx(1.1));
  CHECK(log.sample(0, 0).axle_y_m == Approx(0.6));
  CHECK(log.sample(0, 1).axle_x_m == Approx(-1.2 - 0.05 * std::cos(3.1)));
  CHECK(log.start_s() == 0.0);
  CHECK(log.end_s() == 2.0);
}

TEST_CASE("run log: linear interpolation, headings along the shorter arc", "[pictures]") {
  const RunFolderContents log = read_run_folder(synthetic_run("interpolate"));
  const RobotSample mid = log.pose_at(0, 1.5);
  CHECK(mid.x_m == Approx(1.0));
  CHECK(mid.y_m == Approx(0.5));
  // pi -> -pi/2 = 3 pi / 2 turns by +pi/2, through 5 pi / 4.
  CHECK(std::cos(mid.theta_rad) == Approx(std::cos(1.25 * std::numbers::pi)));
  CHECK(std::sin(mid.theta_rad) == Approx(std::sin(1.25 * std::numbers::pi)));
  // Exactly the samples at sample times.
  CHECK(log.pose_at(0, 1.0).x_m == 1.0);
  CHECK(log.pose_at(1, 2.0).theta_rad == -3.1);
  // 3.1 -> -3.1 crosses +-pi, not 0.
  const double th = log.pose_at(1, 0.5).theta_rad;
  CHECK(std::abs(std::remainder(th - std::numbers::pi, 2.0 * std::numbers::pi)) < 1e-12);
  CHECK(interpolate_angle(0.1, -0.1, 0.5) == Approx(0.0).margin(1e-15));
  CHECK(std::cos(interpolate_angle(3.0, -3.0, 0.5)) == Approx(-1.0));
  // Times outside the run.
  CHECK(log.covers(2.0));
  CHECK_FALSE(log.covers(2.1));
  CHECK_FALSE(log.covers(-0.5));
  CHECK_FALSE(log.covers(std::nan("")));
  CHECK_THROWS_WITH(log.checked_time(5.0), Catch::Contains("outside the run") && Catch::Contains("0 .. 2 s"));
}

TEST_CASE("run log: axle columns of physics runs are used", "[pictures]") {
  const std::string csv =
      "t_s,robot,x_m,y_m,theta_rad,v_mps,omega_radps,axle_x_m,axle_y_m,extra\n"
      "0,1,1.2,0.6,0,0,0,1.05,0.61,7\n"
      "0,2,-1.2,0.7,0,0,0,-1.3,0.7,7\n";
  const RunFolderContents log = read_run_folder(synthetic_run("axle", csv));
  CHECK(log.logged_axle);
  CHECK(log.sample(0, 0).axle_x_m == 1.05);
  CHECK(log.sample(0, 0).axle_y_m == 0.61);
}

TEST_CASE("run log: clear errors", "[pictures]") {
  const fs::path base = fresh_dir("errors");
  CHECK_THAT(error_of(base / "missing"), Catch::Contains("does not exist"));
  CHECK_THAT(error_of(base), Catch::Contains("has no scenario.yaml"));
  write_text(base / "scenario.yaml", kScenario);
  CHECK_THAT(error_of(base), Catch::Contains("has no trajectory.csv"));
  write_text(base / "trajectory.csv", "");
  CHECK_THAT(error_of(base), Catch::Contains("trajectory.csv is empty"));
  write_text(base / "trajectory.csv", "t_s,robot,x_m,y_m,theta_rad,v_mps,omega_radps\n");
  CHECK_THAT(error_of(base), Catch::Contains("no samples"));
  write_text(base / "trajectory.csv", "t_s,robot,x_m\n0,1,0\n");
  CHECK_THAT(error_of(base), Catch::Contains("trajectory.csv:1:") && Catch::Contains("no column 'y_m'"));

  const std::string header = "t_s,robot,x_m,y_m,theta_rad,v_mps,omega_radps\n";
  struct Bad {
    std::string rows;
    std::string expected;
  };
  for (const Bad& bad :
       {Bad{"0,1,0,0,0,0,0\n0,2,0,0\n", "trajectory.csv:3: expected 7 fields, got 4"},
        Bad{"0,1,0,zero,0,0,0\n", "trajectory.csv:2: y_m 'zero' is not a finite number"},
        Bad{"0,1,0,nan,0,0,0\n", "trajectory.csv:2: y_m 'nan' is not a finite number"},
        Bad{"0,3,0,0,0,0,0\n", "trajectory.csv:2: robot '3' is not a robot of the scenario (1..2)"},
        Bad{"0,1,0,0,0,0,0\n0,1,0,0,0,0,0\n", "trajectory.csv:3: robot 1 appears twice"},
        Bad{"1,1,0,0,0,0,0\n1,2,0,0,0,0,0\n0,1,0,0,0,0,0\n", "trajectory.csv:4: time 0 s comes after 1 s"},
        Bad{"0,1,0,0,0,0,0\n1,1,0,0,0,0,0\n1,2,0,0,0,0,0\n", "trajectory.csv:2: time 0 s has no rows for robot(s) 2"},
        Bad{"0,1,0,0,0,0,0\n\n0,2,0,0,0,0,0\n", "trajectory.csv:3: empty line"}}) {
    write_text(base / "trajectory.csv", header + bad.rows);
    CHECK_THAT(error_of(base), Catch::Contains(bad.expected));
  }
  // A cut-short last block is left out with a note.
  write_text(base / "trajectory.csv", header + "0,1,0,0,0,0,0\n0,2,0,0,0,0,0\n1,1,0,0,0,0,0\n");
  const RunFolderContents log = read_run_folder(base);
  CHECK(log.times_s.size() == 1);
  REQUIRE(log.notes.size() == 1);
  CHECK_THAT(log.notes[0], Catch::Contains("lack robot(s) 2"));
}

TEST_CASE("run pictures: what a snapshot holds", "[pictures]") {
  const RunPictures pictures(read_run_folder(synthetic_run("frame")));
  const r::Frame f = pictures.snapshot(1.0);
  CHECK(f.caption == pictures.log().scenario.name + " \u00b7 hybrid \u00b7 t = 1.0 s");
  CHECK(f.scale_bar_m == 0.5);
  CHECK_FALSE(f.legend.empty());
  CHECK(f.view.x_min_m == -1.6);
  CHECK(f.view.y_max_m == 1.0);
  REQUIRE(f.robots.size() == 2);
  // Robot 1 at P = (1, 0.6) heading pi: the axle centre is 0.1 m behind, at (1.1, 0.6).
  CHECK(f.robots[0].position_m.x == Approx(1.1));
  CHECK(f.robots[0].position_m.y == Approx(0.6));
  CHECK(f.robots[0].lookahead_m == Approx(0.1));
  CHECK(f.robots[0].collision_radius_m == Approx(0.15));
  CHECK(f.robots[0].body_radius_m == Approx(0.055));
  CHECK_FALSE(f.robots[0].ghost);
  // The whole path (trail_s 0): from (1.2, 0.6) to (1, 0.6).
  REQUIRE(f.trails.size() == 2);
  CHECK(f.trails[0].points_m.front() == r::Vec2{1.2, 0.6});
  CHECK(f.trails[0].points_m.back() == r::Vec2{1.0, 0.6});
  // The goal of robot 2 at (-1, -0.5), in its colour.
  REQUIRE(f.goals.size() == 1);
  CHECK(f.goals[0].position_m.x == Approx(-1.0).margin(1e-12));
  CHECK(f.goals[0].position_m.y == Approx(-0.5).margin(1e-12));
  CHECK(f.goals[0].robot == std::size_t{1});
  // The formation link, the disc body, its zero set and the patrol circle.
  REQUIRE(f.links.size() == 1);
  CHECK(f.links[0].robot_a == 0);
  CHECK(f.links[0].robot_b == 1);
  REQUIRE(f.obstacles.size() == 1);
  CHECK(f.obstacles[0].shape == r::ObstacleBody::Shape::Disc);
  CHECK(f.obstacles[0].radius_m == 0.1);
  REQUIRE(f.curves.size() == 2);
  CHECK(f.curves[0].dash_px > 0.0);  // the obstacle's zero set, dashed
  CHECK(f.curves[1].closed);         // the patrol circle, solid
  CHECK(f.curves[1].dash_px == 0.0);
  CHECK(f.curves[1].color == pictures.style().patrol_curve);
  for (const auto& p : f.curves[1].points_m) CHECK(std::hypot(p.x, p.y) == Approx(0.5).epsilon(1e-10));

  SECTION("a trail length keeps the last seconds only") {
    PictureStyle style;
    style.trail_s = 0.5;
    const RunPictures short_trail(read_run_folder(synthetic_run("trail")), style);
    const r::Frame g = short_trail.snapshot(1.5);
    CHECK(g.trails[0].points_m.front().x == Approx(1.0));  // P at t = 1
    CHECK(g.trails[0].points_m.back().y == Approx(0.5));   // P at t = 1.5
  }
  SECTION("collision circles and links can be left out") {
    PictureStyle style;
    style.collision_circles = false;
    style.formation_links = false;
    const RunPictures plain(read_run_folder(synthetic_run("plain")), style);
    const r::Frame g = plain.snapshot(0.0);
    CHECK_FALSE(g.robots[0].collision_radius_m.has_value());
    CHECK(g.links.empty());
    CHECK(g.trails.empty());  // nothing driven yet
  }
  SECTION("times outside the run are refused") {
    CHECK_THROWS_AS(pictures.snapshot(2.5), RunFolderError);
    CHECK_THROWS_AS(pictures.snapshot(-1.0), RunFolderError);
  }
}

TEST_CASE("run pictures: the overview", "[pictures]") {
  const RunPictures pictures(read_run_folder(synthetic_run("overview")));
  const r::Frame f = pictures.overview();
  CHECK(f.caption == pictures.log().scenario.name + " \u00b7 hybrid \u00b7 t = 0.0 .. 2.0 s");
  // The legend names the start poses (ghosts) and the paths.
  std::vector<std::string> texts;
  for (const auto& item : f.legend) texts.push_back(item.text);
  CHECK(std::find(texts.begin(), texts.end(), "start pose") != texts.end());
  CHECK(std::find(texts.begin(), texts.end(), "path") != texts.end());
  PictureStyle plain;
  plain.legend = false;
  const RunPictures without(read_run_folder(synthetic_run("overview-plain")), plain);
  CHECK(without.overview().legend.empty());
  CHECK(without.overview().scale_bar_m == 0.0);
  REQUIRE(f.robots.size() == 4);  // end poses, then start poses as ghosts
  CHECK_FALSE(f.robots[0].ghost);
  CHECK(f.robots[2].ghost);
  CHECK(f.robots[2].position_m.x == Approx(1.1));        // start axle of robot 1
  CHECK(f.robots[0].position_m.y == Approx(0.5));        // end axle of robot 1: P (1, 0.4) heading -pi/2
  CHECK(f.robots[2].accent_color == r::robot_color(0));  // ghosts keep their robot's colour
  REQUIRE(f.trails.size() == 2);
  CHECK(f.trails[0].points_m.size() == 3);
  CHECK(f.trails[0].points_m.back() == r::Vec2{1.0, 0.4});
}

TEST_CASE("run pictures: file names, captions, frame times, sizes", "[pictures]") {
  CHECK(snapshot_file_name(10.0, 400.0) == "t_010.00.png");
  CHECK(snapshot_file_name(0.0, 20.0) == "t_000.00.png");
  CHECK(snapshot_file_name(2.5, 20.0) == "t_002.50.png");
  CHECK(snapshot_file_name(1500.0, 2000.0) == "t_1500.00.png");
  CHECK(frame_file_name(123) == "000123.png");
  // Past 999 s the integer part is padded to the run's last time, so names sort by time.
  std::vector<std::string> names;
  for (double t : {2000.0, 500.0, 20.0, 1999.5}) names.push_back(snapshot_file_name(t, 2000.0));
  CHECK(names == std::vector<std::string>{"t_2000.00.png", "t_0500.00.png", "t_0020.00.png", "t_1999.50.png"});
  std::sort(names.begin(), names.end());
  CHECK(names == std::vector<std::string>{"t_0020.00.png", "t_0500.00.png", "t_1999.50.png", "t_2000.00.png"});
  CHECK(snapshot_file_name(12000.0, 12000.0) == "t_12000.00.png");
  // The caption and the name say the same time: --at 0.05 is "t = 0.05 s" in t_000.05.png.
  CHECK(time_caption(10.0) == "t = 10.0 s");
  CHECK(time_caption(0.05) == "t = 0.05 s");
  CHECK(snapshot_file_name(0.05, 20.0) == "t_000.05.png");
  CHECK(time_caption(12.5) == "t = 12.5 s");
  // A time with a third decimal gets it in every name of the folder and in its caption.
  CHECK(snapshot_decimals({1.0, 2.5}) == 2);
  CHECK(snapshot_decimals({1.0, 0.125}) == 3);
  CHECK(snapshot_file_name(0.125, 20.0, 3) == "t_000.125.png");
  CHECK(snapshot_file_name(1.0, 20.0, 3) == "t_001.000.png");
  CHECK(time_caption(0.125) == "t = 0.125 s");
  const RunFolderContents log = read_run_folder(synthetic_run("times"));
  const auto times = video_times(log, 4.0);
  REQUIRE(times.size() == 9);
  CHECK(times[1] == 0.25);
  CHECK(times.back() == 2.0);
  CHECK(video_times(log, 3.0).size() == 7);
  CHECK_THROWS_AS(video_times(log, 0.0), PictureInputError);
  CHECK_THROWS_AS(video_times(log, -30.0), PictureInputError);
  CHECK(parse_image_size("640x400") == r::ImageSize{640, 400});
  CHECK(parse_image_size("33X17") == r::ImageSize{33, 17});
  for (const char* bad : {"0x800", "640x0", "640", "x", "640x400x2", "-5x10", "abc", "99999x10", ""}) {
    CHECK_THROWS_AS(parse_image_size(bad), PictureInputError);
  }
  CHECK_THROWS_WITH(parse_image_size("0x800"), Catch::Contains("between 1 and 16384 px"));
}

TEST_CASE("run pictures: a robot shows its body colour where the view transform puts it", "[pictures]") {
  const RunPictures pictures(read_run_folder(synthetic_run("pixels")));
  r::FrameRenderer& renderer = shared_renderer();
  for (double t : {0.0, 1.0, 1.5, 2.0}) {
    const r::Frame f = pictures.snapshot(t);
    const r::Image image = renderer.render(f);
    const r::ViewTransform view = renderer.view_transform(f);
    for (std::size_t i = 0; i < f.robots.size(); ++i) {
      const RobotSample pose = pictures.log().pose_at(i, t);
      INFO("t = " << t << ", robot " << i + 1);
      // The axle centre: orange body; the controlled point: a black dot.
      CHECK(near_color(pixel(image, view.to_pixel({pose.axle_x_m, pose.axle_y_m})), r::colors::robotarium_orange, 12));
      CHECK(near_color(pixel(image, view.to_pixel({pose.x_m, pose.y_m})), r::colors::black, 40));
    }
  }
  // The disc obstacle's fill at its centre.
  const r::Frame f = pictures.snapshot(0.0);
  const r::Image image = renderer.render(f);
  const r::ViewTransform view = renderer.view_transform(f);
  CHECK(near_color(pixel(image, view.to_pixel({0.9, -0.6})), f.obstacles[0].fill, 6));
  // Empty arena: white.
  CHECK(near_color(pixel(image, view.to_pixel({-0.3, -0.8})), r::colors::white, 0));
}

TEST_CASE("run pictures: patrol curve pixels lie on the polynomial's zero set", "[pictures]") {
  const RunPictures pictures(read_run_folder(synthetic_run("curve")));
  r::FrameRenderer& renderer = shared_renderer();
  const r::Frame f = pictures.snapshot(0.0);
  const r::Image image = renderer.render(f);
  const r::ViewTransform view = renderer.view_transform(f);
  const double px_m = 1.0 / view.scale_px_per_m();
  const hybridnav::pictures::PlanarPolynomial s(pictures.log().scenario.patrol[0].polynomials[0].polynomial);
  const r::Color curve = pictures.style().patrol_curve;
  std::size_t count = 0;
  double worst_px = 0.0;
  r::Vec2 worst_at{};
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      if (!near_color({p[0], p[1], p[2]}, curve, 10)) continue;
      const r::Vec2 w = view.to_world({x + 0.5, y + 0.5});
      // Skip the robots (wheels and rims antialias through grey), the obstacle's grey outline, the
      // caption in the top-left corner and the arena border.
      bool skip = std::abs(w.x) > 1.55 || std::abs(w.y) > 0.95 || (w.x < -1.0 && w.y > 0.8) ||
                  std::hypot(w.x - 0.9, w.y + 0.6) < 0.15;
      for (const auto& robot : f.robots)
        skip = skip || std::hypot(w.x - robot.position_m.x, w.y - robot.position_m.y) < 0.2;
      if (skip) continue;
      ++count;
      const double d = s.distance_estimate(w.x, w.y) / px_m;
      if (d > worst_px) {
        worst_px = d;
        worst_at = w;
      }
    }
  }
  INFO("curve pixels " << count << ", worst distance " << worst_px << " px at (" << worst_at.x << ", " << worst_at.y
                       << ") m");
  // A 2 px line around a circle of 0.5 m: about 2 * 2 pi * 0.5 * scale core pixels (2400 at 384 px/m).
  CHECK(static_cast<double>(count) > 0.6 * 2.0 * 2.0 * std::numbers::pi * 0.5 * view.scale_px_per_m());
  CHECK(worst_px <= 2.0);
  // And the other way round: every point of the circle has curve pixels next to it.
  for (int k = 0; k < 360; ++k) {
    const double a = k * std::numbers::pi / 180.0;
    const r::Vec2 c = view.to_pixel({0.5 * std::cos(a), 0.5 * std::sin(a)});
    bool found = false;
    for (int dy = -2; dy <= 2 && !found; ++dy) {
      for (int dx = -2; dx <= 2 && !found; ++dx) {
        const std::uint8_t* p = image.pixel(static_cast<int>(c.x) + dx, static_cast<int>(c.y) + dy);
        found = near_color({p[0], p[1], p[2]}, curve, 40);
      }
    }
    INFO("angle " << k << " deg");
    CHECK(found);
  }
}

TEST_CASE("run pictures: files written, identical bytes for the same run", "[pictures]") {
  const fs::path dir = synthetic_run("files");
  const RunPictures pictures(read_run_folder(dir));
  r::FrameRenderer& renderer = shared_renderer();
  const auto written = write_snapshots(pictures, renderer, {0.0, 1.0, 2.0}, dir);
  REQUIRE(written.size() == 3);
  CHECK(written[1] == dir / "snapshots" / "t_001.00.png");
  const fs::path overview = write_overview(pictures, renderer, dir);
  CHECK(overview == dir / "overview.png");
  const r::Image img = r::read_png(overview.string());
  CHECK(img.width == 1280);
  CHECK(img.height == 800);
  // Stale frames of a longer sequence are removed.
  fs::create_directories(dir / "frames");
  write_text(dir / "frames" / "000099.png", "stale");
  write_text(dir / "frames" / "keep.txt", "not a frame");
  std::size_t calls = 0;
  const std::size_t n = write_frames(pictures, renderer, 2.0, dir, [&](std::size_t done, std::size_t total) {
    ++calls;
    CHECK(done <= total);
  });
  CHECK(n == 5);
  CHECK(calls == 5);
  CHECK(fs::exists(dir / "frames" / "000004.png"));
  CHECK_FALSE(fs::exists(dir / "frames" / "000005.png"));
  CHECK_FALSE(fs::exists(dir / "frames" / "000099.png"));
  CHECK(fs::exists(dir / "frames" / "keep.txt"));
  // The same frame twice and from a fresh renderer: the same bytes.
  const auto a = r::encode_png(renderer.render(pictures.snapshot(1.0)));
  const auto b = r::encode_png(renderer.render(pictures.snapshot(1.0)));
  r::FrameRenderer fresh({1280, 800});
  const auto c = r::encode_png(fresh.render(pictures.snapshot(1.0)));
  CHECK(a == b);
  CHECK(a == c);
  // Times are checked before anything is written.
  CHECK_THROWS_AS(write_snapshots(pictures, renderer, {1.0, 9.0}, dir / "other"), RunFolderError);
  CHECK_FALSE(fs::exists(dir / "other"));
  // An output folder that cannot be created.
  CHECK_THROWS_WITH(prepare_output_folder(dir / "trajectory.csv" / "sub"), Catch::Contains("cannot write into"));
}

TEST_CASE("run pictures: zero sets of the paper's scenarios", "[pictures]") {
  // The curves and goals the pictures of Examples 1-3 show, straight from the scenario files.
  const fs::path src = HYBRIDNAV_SOURCE_DIR;
  auto pictures_of = [&](const std::string& name) {
    const fs::path dir = fresh_dir("paper-" + name);
    fs::copy_file(src / "scenarios" / "paper" / (name + ".yaml"), dir / "scenario.yaml");
    const std::size_t n = hybridnav::worlds::load_scenario_file((dir / "scenario.yaml").string()).robots.size();
    std::string csv = "t_s,robot,x_m,y_m,theta_rad,v_mps,omega_radps\n";
    for (std::size_t i = 1; i <= n; ++i) csv += "0," + std::to_string(i) + ",0,0,0,0,0\n";
    write_text(dir / "trajectory.csv", csv);
    return RunPictures(read_run_folder(dir));
  };
  SECTION("Example 1: four goal points") {
    const RunPictures p = pictures_of("example1");
    REQUIRE(p.patrol().size() == 4);
    const double expected[4][2] = {{-1.0, -0.5}, {1.0, 0.5}, {-1.0, 0.5}, {1.0, -0.5}};
    for (std::size_t i = 0; i < 4; ++i) {
      CHECK(p.patrol()[i].lines.empty());
      REQUIRE(p.patrol()[i].goals.size() == 1);
      CHECK(p.patrol()[i].goals[0].x == Approx(expected[i][0]));
      CHECK(p.patrol()[i].goals[0].y == Approx(expected[i][1]));
    }
    CHECK(p.snapshot(0.0).goals.size() == 4);
    CHECK(p.formation_pairs().empty());
    // The four workspace bounds x = +-1.4, y = +-0.8 as straight dashed lines.
    const r::Frame f = p.snapshot(0.0);
    REQUIRE(f.curves.size() == 4);
    for (const auto& c : f.curves) CHECK(c.points_m.size() == 2);
  }
  SECTION("Example 2: one closed curve shared by three robots") {
    const RunPictures p = pictures_of("example2");
    REQUIRE(p.patrol().size() == 1);
    CHECK(p.patrol()[0].robots.size() == 3);
    REQUIRE(p.patrol()[0].lines.size() == 1);
    CHECK(p.patrol()[0].closed[0]);
    const hybridnav::pictures::PlanarPolynomial s(p.log().scenario.patrol[0].polynomials[0].polynomial);
    for (const auto& v : p.patrol()[0].lines[0]) CHECK(s.distance_estimate(v.x, v.y) <= 1e-9);
  }
  SECTION("Example 3: the leader's circle and two formation links") {
    const RunPictures p = pictures_of("example3");
    REQUIRE(p.patrol().size() == 1);
    REQUIRE(p.patrol()[0].lines.size() == 1);
    for (const auto& v : p.patrol()[0].lines[0])
      CHECK(std::hypot(v.x, v.y) == Approx(std::sqrt(1.0 / 8.0)).epsilon(1e-10));
    REQUIRE(p.formation_pairs().size() == 2);
    CHECK(p.formation_pairs()[0] == std::pair<std::size_t, std::size_t>{0, 1});
    CHECK(p.formation_pairs()[1] == std::pair<std::size_t, std::size_t>{0, 2});
  }
}

TEST_CASE("run pictures: --crop shows the robots' extent and clips the curves to it", "[pictures]") {
  PictureStyle style;
  style.crop = true;
  const RunPictures pictures(read_run_folder(synthetic_run("crop")), style);
  const r::Frame f = pictures.snapshot(1.0);
  const r::WorldBounds& v = f.view;
  // Inside the arena, around every logged sample.
  CHECK(v.width_m() < 3.2);
  for (const auto& p : pictures.log().samples) {
    CHECK(p.x_m > v.x_min_m);
    CHECK(p.x_m < v.x_max_m);
    CHECK(p.y_m > v.y_min_m);
    CHECK(p.y_m < v.y_max_m);
  }
  std::size_t points = 0;
  for (const auto& c : f.curves) {
    CHECK_FALSE(c.closed);
    for (const auto& q : c.points_m) {
      ++points;
      CHECK(q.x >= v.x_min_m - 1e-12);
      CHECK(q.x <= v.x_max_m + 1e-12);
      CHECK(q.y >= v.y_min_m - 1e-12);
      CHECK(q.y <= v.y_max_m + 1e-12);
    }
  }
  CHECK(points > 0);
  CHECK_THAT(f.note, Catch::Contains("cropped"));
}

TEST_CASE("run pictures: every snapshot of a run has the same legend (video frames keep one layout)", "[pictures]") {
  const RunPictures pictures(read_run_folder(synthetic_run("legend-stable")));
  const auto texts = [&](double t) {
    std::vector<std::string> out;
    for (const auto& item : pictures.snapshot(t).legend) out.push_back(item.text);
    return out;
  };
  const auto first = texts(0.0);
  CHECK(std::find(first.begin(), first.end(), "trail") != first.end());
  CHECK(texts(1.0) == first);
  CHECK(texts(2.0) == first);
}
