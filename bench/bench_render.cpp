// Benchmarks of render/: a 1280x800 Robotarium frame (4 robots with 30 s trails, a lemniscate patrol
// curve, an obstacle with its dashed zero set, links, goals, caption), timed render-only, PNG-encode-only,
// render + encode + write (a snapshot), and a whole video's worth of frames written to disk.
//
//   bench_render [--video-frames=N] [google-benchmark flags]
// --video-frames (default 300) is the frame count of the video benchmark; 1800 = 60 s at 30 fps.

#include "render/frame_renderer.hpp"
#include "render/png_file.hpp"

#include <benchmark/benchmark.h>

#include <unistd.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

namespace r = hybridnav::render;

namespace {

constexpr double fps = 30.0;

r::Vec2 lemniscate(double t) {
  const double s = std::sin(t);
  const double c = std::cos(t);
  return {1.25 * c / (1.0 + s * s), 1.25 * s * c / (1.0 + s * s)};
}

// The frame at time t_s of a 4-robot patrol; trails hold the last 30 s at 30 fps (900 points each).
r::Frame patrol_frame(double t_s) {
  r::Frame frame;
  frame.view = {-1.6, 1.6, -1.0, 1.0};
  r::Curve patrol;
  for (int i = 0; i < 400; ++i) patrol.points_m.push_back(lemniscate(2.0 * std::numbers::pi * i / 400.0));
  patrol.closed = true;
  patrol.color = r::Color::rgb8(120, 120, 120);
  frame.curves.push_back(patrol);
  r::ObstacleBody box;
  box.center_m = {0.0, 0.62};
  box.size_x_m = 0.5;
  box.size_y_m = 0.22;
  box.yaw_rad = 0.2;
  frame.obstacles.push_back(box);
  r::Curve zero_set;
  for (int i = 0; i < 200; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 200.0;
    zero_set.points_m.push_back(box.center_m + r::rotated({0.38 * std::cos(a), 0.2 * std::sin(a)}, box.yaw_rad));
  }
  zero_set.closed = true;
  zero_set.color = r::Color::rgb8(200, 60, 60);
  zero_set.dash_px = 7.0;
  zero_set.gap_px = 5.0;
  frame.curves.push_back(zero_set);
  const double omega = 0.2;  // rad of curve parameter per second
  for (int k = 0; k < 4; ++k) {
    const double phase = 2.0 * std::numbers::pi * k / 4.0;
    r::Trail trail;
    trail.robot = static_cast<std::size_t>(k);
    const int samples = std::min(900, static_cast<int>(t_s * fps) + 1);
    for (int i = samples - 1; i >= 0; --i) trail.points_m.push_back(lemniscate(phase + omega * (t_s - i / fps)));
    frame.trails.push_back(trail);
    const r::Vec2 p = lemniscate(phase + omega * t_s);
    const r::Vec2 q = lemniscate(phase + omega * t_s + 1e-3);
    r::RobotDrawing robot;
    robot.position_m = p;
    robot.theta_rad = std::atan2(q.y - p.y, q.x - p.x);
    robot.lookahead_m = 0.05;
    robot.collision_radius_m = 0.13;
    frame.robots.push_back(robot);
    frame.goals.push_back({lemniscate(phase + omega * t_s + 0.4), r::GoalMarker::Style::Cross, 12.0, std::nullopt,
                           static_cast<std::size_t>(k)});
  }
  for (std::size_t k = 0; k < 3; ++k) {
    r::FormationLink link;
    link.robot_a = k;
    link.robot_b = k + 1;
    frame.links.push_back(link);
  }
  char caption[32];
  std::snprintf(caption, sizeof caption, "t = %.1f s", t_s);
  frame.caption = caption;
  return frame;
}

std::filesystem::path scratch_dir() {
  auto dir = std::filesystem::temp_directory_path() / ("hybridnav-bench-render-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

r::FrameRenderer& renderer() {
  static r::FrameRenderer instance({1280, 800});  // one context for every benchmark, as in a frame sequence
  return instance;
}

void BM_RenderOnly(benchmark::State& state) {
  const r::Frame frame = patrol_frame(30.0);
  r::Image image;
  for (auto _ : state) {
    renderer().render_into(frame, image);
    benchmark::DoNotOptimize(image.rgba.data());
  }
}

void BM_EncodeOnly(benchmark::State& state) {
  const r::Image image = renderer().render(patrol_frame(30.0));
  const int level = static_cast<int>(state.range(0));
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::vector<std::uint8_t> png = r::encode_png(image, level);
    bytes = png.size();
    benchmark::DoNotOptimize(png.data());
  }
  state.counters["png_kB"] = static_cast<double>(bytes) / 1000.0;
}

void BM_SnapshotRenderEncodeWrite(benchmark::State& state) {
  const r::Frame frame = patrol_frame(30.0);
  const auto dir = scratch_dir();
  const std::string path = (dir / "snapshot.png").string();
  r::Image image;
  for (auto _ : state) {
    renderer().render_into(frame, image);
    r::write_png(path, image);
  }
  std::filesystem::remove_all(dir);
}

void BM_VideoFrames(benchmark::State& state) {
  const int frames = static_cast<int>(state.range(0));
  const auto dir = scratch_dir();
  r::Image image;
  double seconds = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < frames; ++i) {
      const r::Frame frame = patrol_frame(i / fps);
      renderer().render_into(frame, image);
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05d.png", i);
      r::write_png((dir / name).string(), image);
    }
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  const double total_frames = static_cast<double>(frames) * static_cast<double>(state.iterations());
  state.counters["frames"] = frames;
  state.counters["ms_per_frame"] = 1000.0 * seconds / total_frames;
  state.counters["s_for_1800_frames"] = 1800.0 * seconds / total_frames;
  std::filesystem::remove_all(dir);
}

}  // namespace

int main(int argc, char** argv) {
  int video_frames = 300;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--video-frames=", 15) == 0) {
      video_frames = std::max(1, std::atoi(argv[i] + 15));
    } else {
      args.push_back(argv[i]);
    }
  }
  int count = static_cast<int>(args.size());
  benchmark::RegisterBenchmark("BM_RenderOnly/1280x800", BM_RenderOnly)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_EncodeOnly/1280x800/zlib", BM_EncodeOnly)
      ->Arg(1)
      ->Arg(0)
      ->Arg(6)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_SnapshotRenderEncodeWrite/1280x800", BM_SnapshotRenderEncodeWrite)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_VideoFrames/1280x800/frames", BM_VideoFrames)
      ->Arg(video_frames)
      ->Iterations(1)
      ->Unit(benchmark::kSecond);
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
  std::printf("GL: %s\n", renderer().gl_description().c_str());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
