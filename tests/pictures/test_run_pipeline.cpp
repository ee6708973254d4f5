// The run pipeline (engine/run_pipeline.hpp) with the pictures' step: a scenario into a staged run
// folder with its snapshots and plots; a picture that cannot be drawn keeps the run; the folder
// rules of `hybridnav run` (refused without force, replaced with it).

#include "engine/run_folder.hpp"
#include "engine/run_pipeline.hpp"
#include "pictures/run_folder_pictures.hpp"
#include "test_files.hpp"
#include "worlds/scenario_loader.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <string>

using namespace hybridnav;
namespace fs = std::filesystem;

namespace {

worlds::Scenario short_example(bool plots) {
  std::vector<worlds::ScenarioOverride> o;
  for (const char* set :
       {"timing.duration_s=2", "snapshots.times_s=[0, 1]", "snapshots.width_px=120", "snapshots.height_px=90"}) {
    o.push_back(worlds::parse_override(set));
  }
  o.push_back(worlds::parse_override(plots ? "snapshots.plots=true" : "snapshots.plots=false"));
  return worlds::load_scenario_file(std::string(HYBRIDNAV_SOURCE_DIR) + "/scenarios/paper/example1.yaml", o);
}

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("hybridnav-test-pipeline-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(d);
  return d;
}

}  // namespace

TEST_CASE("run pipeline: a scenario into a staged run folder with its snapshots and plots", "[pipeline]") {
  const worlds::Scenario s = short_example(true);
  const fs::path out = fresh("whole");
  engine::RunRequest request;
  request.mode = engine::RunMode::Kinematic;
  request.out = out;
  request.pictures = pictures::draw_run_folder_pictures;
  engine::NumericTable rows;
  request.settings.trajectory = &rows;
  const engine::PipelineResult r = engine::run_pipeline(s, request);
  REQUIRE(r.ok());
  CHECK(r.run.summary.status == engine::RunStatus::Ok);
  REQUIRE(r.snapshots.size() == 2);
  CHECK_FALSE(r.plots.empty());
  for (const auto& p : r.snapshots) CHECK(fs::exists(p));
  for (const auto& p : r.plots) CHECK(fs::exists(p));
  CHECK(r.snapshots[0].parent_path() == out / "snapshots");
  for (const char* f : {"summary.json", "trajectory.csv", "events.csv", "timeseries.csv", "scenario.yaml"}) {
    CHECK(fs::exists(out / f));
  }
  CHECK(rows.rows() > 0);
  // No staging folder is left beside out.
  for (const auto& e : fs::directory_iterator(out.parent_path())) {
    CHECK(e.path().filename().string().rfind(out.filename().string() + ".tmp", 0) == std::string::npos);
  }
  // The folder rules of `hybridnav run`: refused without force, replaced with it.
  CHECK_THROWS_AS(engine::run_pipeline(s, request), engine::RunFolderRefused);
  request.force = true;
  const engine::PipelineResult again = engine::run_pipeline(s, request);
  CHECK(again.ok());
  CHECK_FALSE(again.replaced.empty());
  fs::remove_all(out);
}

TEST_CASE("run pipeline: a picture that cannot be drawn keeps the run, a bad setup changes nothing", "[pipeline]") {
  const worlds::Scenario s = short_example(false);
  const fs::path out = fresh("pictures");
  engine::RunRequest request;
  request.mode = engine::RunMode::Kinematic;
  request.out = out;
  request.pictures = [](const fs::path& folder, const worlds::Scenario&) {
    CHECK(fs::exists(folder / "trajectory.csv"));  // drawn from the finished, staged run
    engine::RunFolderPictures p;
    p.errors.push_back("cannot draw the snapshots: test");
    return p;
  };
  const engine::PipelineResult r = engine::run_pipeline(s, request);
  CHECK(r.run.ok);
  CHECK_FALSE(r.ok());
  CHECK(fs::exists(out / "summary.json"));
  fs::remove_all(out);

  worlds::Scenario overlapping = s;
  overlapping.robots[1].initial = overlapping.robots[0].initial;
  request.mode = engine::RunMode::Physics;
  request.out = fresh("overlap");
  CHECK_THROWS_AS(engine::check_physical_setup(overlapping, engine::RunMode::Physics), std::invalid_argument);
  CHECK_THROWS_AS(engine::run_pipeline(overlapping, engine::build_controller(s), request), std::invalid_argument);
  CHECK_FALSE(fs::exists(request.out));
}
