// view/: what the server may serve (paths, symlinks, methods, ports), the page's data against the
// run folder and the pictures it mirrors, and the page text. The page in a real browser is
// tests/view/browser_view.js.

#include "engine/controller_setup.hpp"
#include "engine/run.hpp"
#include "engine/run_folder_contents.hpp"
#include "pictures/run_pictures.hpp"
#include "pictures/run_plots.hpp"
#include "view/served_folder.hpp"
#include "view/view_data.hpp"
#include "view/view_page.hpp"
#include "view/view_server.hpp"
#include "worlds/scenario_loader.hpp"
#include "worlds/scenario_overrides.hpp"

#include <httplib.h>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using namespace hybridnav;
using nlohmann::json;

namespace {

fs::path root() { return fs::temp_directory_path() / ("hybridnav-test-view-" + std::to_string(getpid())); }
struct RemoveAtExit {
  ~RemoveAtExit() {
    std::error_code ec;
    fs::remove_all(root(), ec);
  }
} remove_at_exit;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = root() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write_text(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// A short kinematic run of Experiment 3 into dir.
fs::path short_run(const std::string& name, double duration_s) {
  const fs::path dir = fresh_dir(name);
  const worlds::Scenario s =
      worlds::load_scenario_file(std::string(HYBRIDNAV_SOURCE_DIR) + "/scenarios/paper/experiment3.yaml",
                                 {worlds::parse_override("timing.duration_s=" + std::to_string(duration_s)),
                                  worlds::parse_override("snapshots.times_s=[]")});
  engine::RunSettings settings;
  settings.out_dir = dir;
  settings.force = true;
  engine::run_scenario(s, engine::build_controller(s), engine::RunMode::Kinematic, settings);
  return dir;
}

// The numbers of a {"f32": BASE64} or {"f64": BASE64} array.
std::vector<double> floats(const json& array) {
  const bool single = array.contains("f32");
  const std::string text = array[single ? "f32" : "f64"];
  std::string bytes;
  unsigned buffer = 0;
  int bits = 0;
  for (char c : text) {
    if (c == '=') break;
    const auto at = std::string_view("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/").find(c);
    REQUIRE(at != std::string_view::npos);
    buffer = (buffer << 6) | static_cast<unsigned>(at);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bytes += static_cast<char>((buffer >> bits) & 0xFF);
    }
  }
  std::vector<double> out;
  const std::size_t size = single ? sizeof(float) : sizeof(double);
  REQUIRE(bytes.size() % size == 0);
  for (std::size_t i = 0; i < bytes.size(); i += size) {
    if (single) {
      float f;
      std::memcpy(&f, bytes.data() + i, size);
      out.push_back(f);
    } else {
      double d;
      std::memcpy(&d, bytes.data() + i, size);
      out.push_back(d);
    }
  }
  return out;
}

}  // namespace

TEST_CASE("view: served files stay inside the named folder", "[view]") {
  const fs::path dir = fresh_dir("served");
  const fs::path outside = fresh_dir("outside");
  write_text(dir / "summary.json", "{}");
  fs::create_directories(dir / "snapshots");
  write_text(dir / "snapshots" / "t_000.00.png", "png");
  write_text(outside / "secret.txt", "secret");
  fs::create_symlink(outside / "secret.txt", dir / "link-out");
  fs::create_directory_symlink(outside, dir / "dir-out");
  fs::create_symlink("summary.json", dir / "link-in");

  CHECK(view::served_file(dir, "summary.json") == fs::canonical(dir / "summary.json"));
  CHECK(view::served_file(dir, "snapshots/t_000.00.png").has_value());
  CHECK(view::served_file(dir, "link-in") == fs::canonical(dir / "summary.json"));
  for (const char* bad : {"", "/etc/passwd", "../outside/secret.txt", "snapshots/../summary.json", "./summary.json",
                          "snapshots//t_000.00.png", "snapshots", "missing.json", "link-out", "dir-out/secret.txt",
                          "snapshots\\t_000.00.png"}) {
    INFO(bad);
    CHECK_FALSE(view::served_file(dir, bad).has_value());
  }
  CHECK_FALSE(view::served_file(dir, std::string_view("summary.json\0x", 14)).has_value());
  CHECK_FALSE(view::served_file(dir / "missing-folder", "summary.json").has_value());
}

TEST_CASE("view: request targets with dots or encoded separators are refused", "[view]") {
  for (const char* bad : {"/files/0/../x", "/files/0/%2e%2e/x", "/files/0/%2E%2e/x", "/files/0/.%2e/x",
                          "/files/0/a%2fb", "/files/0/a%5Cb", "/files/0/a\\b", "/files/0/%00", "/.."}) {
    INFO(bad);
    CHECK(view::refused_target(bad));
  }
  for (const char* good : {"/", "/data.json", "/files/0/summary.json", "/files/1/snapshots/t_010.00.png",
                           "/data/cell/3.json", "/files/0/a%20b.json"}) {
    INFO(good);
    CHECK_FALSE(view::refused_target(good));
  }
}

TEST_CASE("view: the server answers GET only, and a port in use is a clear error", "[view]") {
  const fs::path dir = fresh_dir("server");
  write_text(dir / "summary.json", "{\"ok\": 1}");
  view::ViewContent content;
  content.folders = {dir};
  content.data = [] { return std::string("{\"kind\":\"runs\",\"runs\":[]}"); };
  view::ViewServer server(content, {});
  REQUIRE(server.port() > 0);
  CHECK(server.url() == "http://127.0.0.1:" + std::to_string(server.port()) + "/");
  httplib::Client client("127.0.0.1", server.port());
  auto page = client.Get("/");
  REQUIRE(page);
  CHECK(page->status == 200);
  CHECK(page->body.find("uPlot") != std::string::npos);
  CHECK(client.Get("/data.json")->body == "{\"kind\":\"runs\",\"runs\":[]}");
  CHECK(client.Get("/files/0/summary.json")->body == "{\"ok\": 1}");
  CHECK(client.Get("/files/1/summary.json")->status == 404);
  CHECK(client.Get("/live")->status == 404);
  CHECK(client.Post("/data.json", "x", "text/plain")->status == 405);
  CHECK(client.Put("/files/0/summary.json", "x", "text/plain")->status == 405);
  CHECK(client.Delete("/files/0/summary.json")->status == 405);
  std::ifstream in(dir / "summary.json");
  CHECK(std::string(std::istreambuf_iterator<char>(in), {}) == "{\"ok\": 1}");

  view::ViewServerSettings same;
  same.port = server.port();
  try {
    view::ViewServer second(content, same);
    FAIL("a second server bound the same port");
  } catch (const view::ViewServerError& e) {
    CHECK(std::string(e.what()).find(std::to_string(server.port()) + ": the port is in use") != std::string::npos);
  }
}

TEST_CASE("view: the page data mirrors the run folder, its snapshot scene and its plots", "[view]") {
  const fs::path dir = short_run("run", 4.0);
  const json data = json::parse(view::runs_view_json({dir}));
  REQUIRE(data["kind"] == "runs");
  REQUIRE(data["runs"].size() == 1);
  const json& run = data["runs"][0];
  const engine::RunFolderContents log = engine::read_run_folder(dir);
  CHECK(run["scenario"] == log.scenario.name);

  // Every sample of trajectory.csv: times exact, positions as floats (within 1e-6 m in a 3 m arena).
  const json& traj = run["traj"];
  REQUIRE(traj["n"] == log.robot_count);
  CHECK(floats(traj["t"]) == log.times_s);
  const auto x = floats(traj["x"]), y = floats(traj["y"]);
  REQUIRE(x.size() == log.samples.size());
  REQUIRE(y.size() == log.samples.size());
  for (std::size_t k = 0; k < log.samples.size(); ++k) {
    REQUIRE(std::abs(x[k] - log.samples[k].x_m) <= 1e-6);
    REQUIRE(std::abs(y[k] - log.samples[k].y_m) <= 1e-6);
  }

  // The arena is the snapshot's: the same curves (zero sets) and bodies.
  const pictures::RunPictures pics(log);
  const render::Frame frame = pics.snapshot(log.start_s());
  const json& scene = run["scene"];
  REQUIRE(scene["curves"].size() == frame.curves.size());
  for (std::size_t c = 0; c < frame.curves.size(); ++c) {
    const json& points = scene["curves"][c]["points"];
    REQUIRE(points.size() == 2 * frame.curves[c].points_m.size());
    for (std::size_t i = 0; i < frame.curves[c].points_m.size(); ++i) {
      REQUIRE(std::abs(points[2 * i].get<double>() - frame.curves[c].points_m[i].x) <= 0.5e-5 + 1e-12);
      REQUIRE(std::abs(points[2 * i + 1].get<double>() - frame.curves[c].points_m[i].y) <= 0.5e-5 + 1e-12);
    }
  }
  CHECK(scene["bodies"].size() == frame.obstacles.size());
  CHECK(scene["robots"].size() == log.robot_count);
  CHECK(scene["links"].size() == pics.formation_pairs().size());

  // The plots are the run plots: the same ones, titles and thresholds.
  const auto plots = pictures::run_plots(pictures::read_run_series({dir}));
  REQUIRE(run["plots"]["plots"].size() == plots.size());
  for (std::size_t p = 0; p < plots.size(); ++p) {
    CHECK(run["plots"]["plots"][p]["title"] == plots[p].second.axes.title);
    CHECK(run["plots"]["plots"][p]["refs"].size() == plots[p].second.references.size());
    CHECK(run["plots"]["plots"][p]["series"].size() == plots[p].second.series.size());
  }
  CHECK(run["summary"]["robots"] == log.robot_count);
}

TEST_CASE("view: the page embeds data so that no text in it ends the script", "[view]") {
  view::PageSettings config;
  config.served = false;
  const std::string page = view::page_html(config, "{\"label\":\"</script><script>alert(1)</script>\"}");
  const auto data_at = page.find("id=\"hybridnav-data\">");
  REQUIRE(data_at != std::string::npos);
  const auto end = page.find("</script>", data_at);
  const std::string embedded = page.substr(data_at + 20, end - data_at - 20);
  CHECK(json::parse(embedded)["label"] == "</script><script>alert(1)</script>");
  // Nothing to fetch (no network): no script, style or image loaded from elsewhere.
  CHECK(page.find("<script src") == std::string::npos);
  CHECK(page.find("<link rel=\"stylesheet\"") == std::string::npos);
  CHECK(page.find("url(http") == std::string::npos);
}

TEST_CASE("view: numbers in the page data", "[view]") {
  CHECK(view::fixed_json(1.250000, 5) == "1.25");
  CHECK(view::fixed_json(-0.000001, 5) == "0");
  CHECK(view::fixed_json(3.0, 5) == "3");
  CHECK(view::fixed_json(std::nan(""), 5) == "null");
  CHECK(view::short_json(1.5e-7) == "1.5e-07");
  CHECK(view::short_json(0.0123456789) == "0.0123457");
  CHECK(view::short_json(INFINITY) == "null");
  CHECK(view::base64("") == "");
  CHECK(view::base64("f") == "Zg==");
  CHECK(view::base64("fo") == "Zm8=");
  CHECK(view::base64("foobar") == "Zm9vYmFy");
  CHECK(floats(json::parse(view::float_array_json({1.5, -2.25, 1e-300}, false))) ==
        std::vector<double>{1.5, -2.25, 1e-300});
  CHECK(floats(json::parse(view::float_array_json({0.1}, true))).front() == static_cast<double>(0.1F));
}
