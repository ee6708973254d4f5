// `hybridnav render` and the snapshots of `hybridnav run`, through the built executable
// (HYBRIDNAV_BINARY), on a real kinematic run folder. Headless.

#include "cli_test_support.hpp"
#include "render/frame_renderer.hpp"
#include "render/png_file.hpp"
#include "render/view_transform.hpp"

#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
namespace r = hybridnav::render;

using hybridnav::test::CliOutcome;
using hybridnav::test::run_hybridnav;

namespace {

fs::path test_root() { return fs::temp_directory_path() / ("hybridnav-test-render-" + std::to_string(getpid())); }

// Removes this process's temporary folders when the tests end.
struct RemoveAtExit {
  ~RemoveAtExit() {
    std::error_code ec;
    fs::remove_all(test_root(), ec);
  }
} remove_at_exit;

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

std::vector<char> file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Experiment 3 in kinematic mode (unicycle model: the logged heading at t = 0 is the scenario's 0),
// 3 s long, snapshots at 0, 1.5 and 3 s. Made once for all test cases.
const fs::path& real_run() {
  static const fs::path dir = [] {
    const fs::path d = test_root() / "run";
    fs::remove_all(test_root());
    fs::create_directories(test_root());
    const CliOutcome run =
        run_hybridnav("run '" HYBRIDNAV_SOURCE_DIR "/scenarios/paper/experiment3.yaml' --mode kinematic --out " + q(d) +
                      " --set timing.duration_s=3 --set 'snapshots.times_s=[0, 1.5, 3]'");
    INFO(run.output);
    REQUIRE(run.status == 0);
    return d;
  }();
  return dir;
}

// Robot colour check at the pixel the view transform predicts.
bool orange_at(const r::Image& image, const r::ViewTransform& view, r::Vec2 world) {
  const r::Vec2 px = view.to_pixel(world);
  const std::uint8_t* p = image.pixel(static_cast<int>(px.x), static_cast<int>(px.y));
  return std::abs(p[0] - 242) <= 12 && std::abs(p[1] - 135) <= 12 && std::abs(p[2] - 34) <= 12;
}

}  // namespace

TEST_CASE("render command: hybridnav run writes the scenario's snapshots", "[render_command]") {
  const fs::path& run = real_run();
  for (const char* name : {"t_000.00.png", "t_001.50.png", "t_003.00.png"}) {
    INFO(name);
    CHECK(fs::exists(run / "snapshots" / name));
  }
  // The other outputs are there too.
  for (const char* name : {"summary.json", "trajectory.csv", "events.csv", "scenario.yaml"})
    CHECK(fs::exists(run / name));
  // The report lists them.
  const fs::path again = test_root() / "run-again";
  const CliOutcome r2 =
      run_hybridnav("run '" HYBRIDNAV_SOURCE_DIR "/scenarios/paper/experiment3.yaml' --mode kinematic --out " +
                    q(again) + " --set timing.duration_s=1 --set 'snapshots.times_s=[0, 1, 50]'");
  INFO(r2.output);
  CHECK(r2.status == 0);
  CHECK_THAT(r2.output, Catch::Contains("snapshot " + (again / "snapshots" / "t_001.00.png").string()));
  CHECK_FALSE(fs::exists(again / "snapshots" / "t_050.00.png"));  // after the end of the run
}

TEST_CASE("render command: robots where the view transform puts them, sizes, letterboxing", "[render_command]") {
  const fs::path& run = real_run();
  const r::WorldBounds arena{-1.6, 1.6, -1.0, 1.0};
  const double margin = r::FrameStyle{}.margin_px;
  // Start poses of Experiment 3: P at (-1, -0.6), (-0.5, 0), (-1, 0.6), heading 0, L = 0.1.
  const std::vector<r::Vec2> axles{{-1.1, -0.6}, {-0.6, 0.0}, {-1.1, 0.6}};
  {
    const fs::path plain = test_root() / "no-legend";
    REQUIRE(run_hybridnav("render " + q(run) + " --at 0 --no-legend --quiet --out " + q(plain)).status == 0);
    const r::Image image = r::read_png((plain / "snapshots" / "t_000.00.png").string());
    REQUIRE(image.size() == r::ImageSize{1280, 800});
    const r::ViewTransform view(arena, image.size(), margin);
    for (const auto& a : axles) CHECK(orange_at(image, view, a));
    CHECK_FALSE(orange_at(image, view, {0.0, -0.6}));
  }
  for (const std::string size : {"640x400", "500x500", "301x173"}) {
    const fs::path out = test_root() / ("size-" + size);
    const CliOutcome rc = run_hybridnav("render " + q(run) + " --at 0 --no-legend --size " + size + " --out " + q(out));
    INFO(rc.output);
    REQUIRE(rc.status == 0);
    const r::Image image = r::read_png((out / "snapshots" / "t_000.00.png").string());
    const auto x = size.find('x');
    CHECK(image.width == std::stoi(size.substr(0, x)));
    CHECK(image.height == std::stoi(size.substr(x + 1)));
    const r::ViewTransform view(arena, image.size(), margin);
    if (image.width >= 500) {
      for (const auto& a : axles) CHECK(orange_at(image, view, a));
    }
    // Letterboxing: the square image has white bands above and below the arena.
    if (size == "500x500") {
      const std::uint8_t* top = image.pixel(250, 20);
      CHECK((top[0] == 255 && top[1] == 255 && top[2] == 255));
    }
  }
}

TEST_CASE("render command: snapshots, --at, --overview, --frames", "[render_command]") {
  const fs::path& run = real_run();
  const fs::path out = test_root() / "all";
  const CliOutcome rc =
      run_hybridnav("render " + q(run) + " --out " + q(out) + " --at 0.5 2 --overview --frames --fps 10");
  INFO(rc.output);
  REQUIRE(rc.status == 0);
  CHECK(fs::exists(out / "snapshots" / "t_000.50.png"));
  CHECK(fs::exists(out / "snapshots" / "t_002.00.png"));
  CHECK(fs::exists(out / "overview.png"));
  CHECK(fs::exists(out / "frames" / "000000.png"));
  CHECK(fs::exists(out / "frames" / "000030.png"));  // 0, 0.1, ..., 3 s
  CHECK_FALSE(fs::exists(out / "frames" / "000031.png"));
  CHECK_THAT(rc.output, Catch::Contains("wrote " + (out / "overview.png").string()));
  CHECK_THAT(rc.output, Catch::Contains("wrote 31 frames"));
  CHECK_THAT(rc.output, Catch::Contains("ffmpeg -framerate 10 -i " + (out / "frames" / "%06d.png").string() +
                                        " -c:v libx264 -pix_fmt yuv420p " + (out / "video.mp4").string()));
  // The old spelling --frames FPS: the same frames, with a notice.
  const fs::path old = test_root() / "old-frames";
  const CliOutcome legacy = run_hybridnav("render " + q(run) + " --out " + q(old) + " --frames 10");
  INFO(legacy.output);
  REQUIRE(legacy.status == 0);
  CHECK(fs::exists(old / "frames" / "000030.png"));
  CHECK_FALSE(fs::exists(old / "frames" / "000031.png"));
  CHECK_THAT(legacy.output, Catch::Contains("--frames 10 is the old spelling of --frames --fps 10"));
  // Default: the scenario's snapshot times, into the run folder.
  const CliOutcome def = run_hybridnav("render " + q(run));
  INFO(def.output);
  REQUIRE(def.status == 0);
  CHECK_THAT(def.output, Catch::Contains("wrote " + (run / "snapshots" / "t_001.50.png").string()));
}

TEST_CASE("render command: the same run folder gives the same PNG bytes", "[render_command]") {
  const fs::path& run = real_run();
  const fs::path a = test_root() / "same-a";
  const fs::path b = test_root() / "same-b";
  REQUIRE(run_hybridnav("render " + q(run) + " --at 1.25 --overview --out " + q(a)).status == 0);
  REQUIRE(run_hybridnav("render " + q(run) + " --at 1.25 --overview --out " + q(b)).status == 0);
  for (const fs::path& rel : {fs::path("snapshots") / "t_001.25.png", fs::path("overview.png")}) {
    INFO(rel);
    const auto bytes = file_bytes(a / rel);
    CHECK(bytes.size() > 1000);
    CHECK(bytes == file_bytes(b / rel));
  }
  // The snapshot `run` wrote and the one `render` writes are the same too.
  const fs::path c = test_root() / "same-c";
  REQUIRE(run_hybridnav("render " + q(run) + " --at 1.5 --out " + q(c)).status == 0);
  CHECK(file_bytes(c / "snapshots" / "t_001.50.png") == file_bytes(run / "snapshots" / "t_001.50.png"));
}

TEST_CASE("render command: errors give one message and exit code 2", "[render_command]") {
  const fs::path& run = real_run();
  const fs::path root = test_root();
  fs::create_directories(root / "empty");
  // A run folder whose trajectory has a bad row.
  const fs::path broken = root / "broken";
  fs::create_directories(broken);
  fs::copy_file(run / "scenario.yaml", broken / "scenario.yaml", fs::copy_options::overwrite_existing);
  {
    std::ofstream out(broken / "trajectory.csv");
    out << "t_s,robot,x_m,y_m,theta_rad,v_mps,omega_radps\n0,1,0,0,0,0,0\n0,2,0,oops,0,0,0\n";
  }
  struct Case {
    std::string args;
    std::string message;
  };
  const std::vector<Case> cases{
      {"render " + q(run) + " --size 0x800", "invalid size '0x800'"},
      {"render " + q(run) + " --size 640by400", "expected WIDTHxHEIGHT"},
      {"render " + q(root / "empty"), "has no scenario.yaml"},
      {"render " + q(root / "nowhere"), "does not exist"},
      {"render " + q(broken), "trajectory.csv:3: y_m 'oops' is not a finite number"},
      {"render " + q(run) + " --at 99", "time 99 s is outside the run"},
      {"render " + q(run) + " --at -1", "outside the run"},
      {"render " + q(run) + " --frames --fps 0", "invalid frame rate"},
      {"render " + q(run) + " --frames ten", "'ten' is not a frame rate"},
      {"render " + q(run) + " --out " + q(run / "summary.json" / "pictures"), "cannot write into"},
  };
  for (const auto& c : cases) {
    const CliOutcome rc = run_hybridnav(c.args);
    INFO(c.args << "\n" << rc.output);
    CHECK(rc.status == 2);
    CHECK_THAT(rc.output, Catch::Contains(c.message));
    CHECK_THAT(rc.output, Catch::StartsWith("hybridnav render: "));
    CHECK(std::count(rc.output.begin(), rc.output.end(), '\n') == 1);  // one line
  }
  // Nothing was written for refused requests.
  CHECK_FALSE(fs::exists(run / "snapshots" / "t_099.00.png"));
}

TEST_CASE("render command: --compare puts the controllers' overviews side by side", "[render_command]") {
  const fs::path& first = real_run();  // made first: it clears the test folder
  const fs::path orca = test_root() / "run-orca";
  const CliOutcome run =
      run_hybridnav("run '" HYBRIDNAV_SOURCE_DIR "/scenarios/paper/experiment3.yaml' --mode kinematic --out " +
                    q(orca) + " --set timing.duration_s=3 --set controller.type=orca");
  INFO(run.output);
  REQUIRE(run.status == 0);
  const fs::path out = test_root() / "compare";
  const CliOutcome r =
      run_hybridnav("render " + q(first) + " --compare " + q(orca) + " --size 400x250 --out " + q(out) + " --quiet");
  INFO(r.output);
  REQUIRE(r.status == 0);
  const r::Image both = r::read_png((out / "overview_compare.png").string());
  CHECK(both.width == 800);
  CHECK(both.height == 250);
  // The right panel differs from the left one (another controller's paths, its caption).
  std::size_t differing = 0;
  for (int y = 0; y < 250; ++y) {
    for (int x = 0; x < 400; ++x) {
      differing += std::equal(both.pixel(x, y), both.pixel(x, y) + 4, both.pixel(x + 400, y)) ? 0 : 1;
    }
  }
  CHECK(differing > 100);
  // Three runs wrap onto a 2 x 2 grid instead of growing to three panels' width.
  const fs::path out3 = test_root() / "compare3";
  const CliOutcome r3 = run_hybridnav("render " + q(first) + " --compare " + q(orca) + " " + q(first) +
                                      " --size 400x250 --out " + q(out3) + " --quiet");
  INFO(r3.output);
  REQUIRE(r3.status == 0);
  const r::Image three = r::read_png((out3 / "overview_compare.png").string());
  CHECK(three.width == 800);
  CHECK(three.height == 500);
  std::size_t third_equal_first = 0, empty_cell_white = 0;
  for (int y = 0; y < 250; ++y) {
    for (int x = 0; x < 400; ++x) {
      third_equal_first += std::equal(three.pixel(x, y), three.pixel(x, y) + 4, three.pixel(x, y + 250)) ? 1 : 0;
      const unsigned char* p = three.pixel(x + 400, y + 250);
      empty_cell_white += p[0] == 255 && p[1] == 255 && p[2] == 255 ? 1 : 0;
    }
  }
  CHECK(third_equal_first == 400u * 250u);  // the same run, drawn again below the first
  CHECK(empty_cell_white == 400u * 250u);
  const CliOutcome huge = run_hybridnav("render " + q(first) + " --compare " + q(orca) + " " + q(orca) + " " + q(orca) +
                                        " --size 8000x5000 --out " + q(test_root() / "compare-huge") + " --quiet");
  CHECK(huge.status == 2);
  CHECK_THAT(huge.output, Catch::Contains("--compare with 4 runs makes a 16000x10000 px picture"));
  const CliOutcome missing =
      run_hybridnav("render " + q(real_run()) + " --compare " + q(test_root() / "nope") + " --quiet");
  CHECK(missing.status == 2);
}

TEST_CASE("render command: --plots of one run and of several runs", "[render_command][plots]") {
  const fs::path& run = real_run();
  const fs::path out = test_root() / "plots";
  const CliOutcome rc = run_hybridnav("render " + q(run) + " --plots --out " + q(out));
  INFO(rc.output);
  REQUIRE(rc.status == 0);
  for (const char* name : {"V.png", "target_distance.png", "distances.png", "gains.png", "chi.png", "wheels.png"}) {
    INFO(name);
    REQUIRE(fs::exists(out / "plots" / name));
    const r::Image image = r::read_png((out / "plots" / name).string());
    CHECK(image.size() == r::ImageSize{960, 600});
  }
  CHECK_FALSE(fs::exists(out / "plots" / "slip.png"));  // a kinematic run has no slip
  CHECK_FALSE(fs::exists(out / "snapshots"));           // --plots alone draws no snapshots
  // Same input, same bytes.
  const fs::path again = test_root() / "plots-again";
  REQUIRE(run_hybridnav("render " + q(run) + " --plots --quiet --out " + q(again)).status == 0);
  for (const char* name : {"V.png", "distances.png", "wheels.png"})
    CHECK(file_bytes(out / "plots" / name) == file_bytes(again / "plots" / name));
  // Two runs on one plot: another controller.
  const fs::path orca = test_root() / "plots-orca";
  REQUIRE(run_hybridnav("run '" HYBRIDNAV_SOURCE_DIR
                        "/scenarios/paper/experiment3.yaml' --mode kinematic --quiet --out " +
                        q(orca) + " --set timing.duration_s=3 --set controller.type=orca")
              .status == 0);
  const fs::path both = test_root() / "plots-both";
  const CliOutcome two = run_hybridnav("render " + q(run) + " " + q(orca) + " --plots --out " + q(both));
  INFO(two.output);
  REQUIRE(two.status == 0);
  CHECK(fs::exists(both / "plots" / "V.png"));
  CHECK(fs::exists(both / "plots" / "safety.png"));  // the ORCA run's active constraints
  CHECK(file_bytes(both / "plots" / "V.png") != file_bytes(out / "plots" / "V.png"));
  // snapshots.plots: true makes `run` write them too.
  const fs::path with_plots = test_root() / "run-with-plots";
  const CliOutcome ran = run_hybridnav(
      "run '" HYBRIDNAV_SOURCE_DIR "/scenarios/paper/experiment3.yaml' --mode kinematic --out " + q(with_plots) +
      " --set timing.duration_s=1 --set 'snapshots.times_s=[]' --set snapshots.plots=true");
  INFO(ran.output);
  CHECK(ran.status == 0);
  CHECK(fs::exists(with_plots / "plots" / "V.png"));
  CHECK_THAT(ran.output, Catch::Contains("plot " + (with_plots / "plots" / "V.png").string()));
  // Several runs without --plots are refused; a run without timeseries.csv says what to do.
  const CliOutcome refused = run_hybridnav("render " + q(run) + " " + q(orca));
  CHECK(refused.status == 2);
  CHECK_THAT(refused.output, Catch::Contains("only with --plots"));
  const fs::path old = test_root() / "plots-old-run";
  fs::create_directories(old);
  for (const char* f : {"scenario.yaml", "trajectory.csv"}) fs::copy_file(run / f, old / f);
  const CliOutcome missing = run_hybridnav("render " + q(old) + " --plots");
  CHECK(missing.status == 2);
  CHECK_THAT(missing.output, Catch::Contains("timeseries.csv does not exist"));
}

TEST_CASE("render command: --video through ffmpeg, frame count and duration by ffprobe", "[render_command][video]") {
  const fs::path& run = real_run();  // 3 s
  if (std::system("command -v ffprobe >/dev/null 2>&1") != 0) {
    FAIL("ffmpeg/ffprobe are not installed: scripts/install-deps.sh installs them");
  }
  const fs::path out = test_root() / "video";
  fs::create_directories(out);
  // 3 s at speed 2 and 10 fps: frames at 0, 0.2, ..., 3.0 s of simulation: 16 frames, 1.6 s of video.
  const CliOutcome rc =
      run_hybridnav("render " + q(run) + " --video " + q(out / "a.mp4") + " --fps 10 --speed 2 --size 320x200");
  INFO(rc.output);
  REQUIRE(rc.status == 0);
  CHECK_THAT(rc.output, Catch::Contains("16 frames"));
  CHECK_THAT(rc.output, Catch::Contains("video frame 16/16"));  // progress, also off a terminal
  const auto probe = [](const std::string& args) {
    std::string text;
    FILE* pipe = popen(("ffprobe -v error " + args + " 2>&1").c_str(), "r");
    REQUIRE(pipe != nullptr);
    char buffer[256];
    while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) text += buffer;
    pclose(pipe);
    return text;
  };
  const std::string frames =
      probe("-count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 " + q(out / "a.mp4"));
  CHECK(std::stoi(frames) == 16);
  const std::string duration = probe("-show_entries format=duration -of csv=p=0 " + q(out / "a.mp4"));
  CHECK(std::stod(duration) == Approx(1.6).margin(0.05));
  // Same input, same bytes; and a GIF.
  REQUIRE(
      run_hybridnav("render " + q(run) + " --video " + q(out / "b.mp4") + " --fps 10 --speed 2 --size 320x200 --quiet")
          .status == 0);
  CHECK(file_bytes(out / "a.mp4") == file_bytes(out / "b.mp4"));
  REQUIRE(run_hybridnav("render " + q(run) + " --gif " + q(out / "c.gif") + " --fps 5 --speed 3 --size 160x100 --quiet")
              .status == 0);
  const std::string gif_frames =
      probe("-count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 " + q(out / "c.gif"));
  CHECK(std::stoi(gif_frames) == 6);  // 0, 0.6, ..., 3.0 s
  // A missing ffmpeg is a clear error.
  const std::string no_ffmpeg = std::string("env PATH=/nonexistent '") + HYBRIDNAV_BINARY + "' render " + q(run) +
                                " --video " + q(out / "e.mp4") + " --size 160x100 2>&1";
  FILE* pipe = popen(no_ffmpeg.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string text;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) text += buffer;
  const int status = pclose(pipe);
  CHECK(WEXITSTATUS(status) == 2);
  CHECK_THAT(text, Catch::Contains("ffmpeg is not installed"));
  CHECK_FALSE(fs::exists(out / "e.mp4"));
}

TEST_CASE("render command: --frames reports progress off a terminal", "[render_command]") {
  const fs::path& run = real_run();
  const fs::path out = test_root() / "frames-progress";
  const CliOutcome rc = run_hybridnav("render " + q(run) + " --frames 5 --size 160x100 --out " + q(out));
  INFO(rc.output);
  REQUIRE(rc.status == 0);
  CHECK_THAT(rc.output, Catch::Contains("writing 16 PNG frames"));
  CHECK_THAT(rc.output, Catch::Contains("frame 1/16"));
  CHECK_THAT(rc.output, Catch::Contains("frame 16/16 (100 %)"));
}
