// The hybridnav executable end to end: help, exit codes, messages, and no outputs on bad input.

#include "cli_test_support.hpp"
#include "test_files.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

using hybridnav::test::CliOutcome;
using hybridnav::test::run_hybridnav;

namespace {

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("hybridnav-cli-" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

}  // namespace

TEST_CASE("help describes the subcommands", "[cli]") {
  const CliOutcome top = run_hybridnav("--help");
  CHECK(top.status == 0);
  for (const char* sub : {"validate", "design", "run", "render", "sweep", "merge"})
    CHECK_THAT(top.output, Catch::Contains(sub));
  const CliOutcome v = run_hybridnav("validate --help");
  CHECK(v.status == 0);
  CHECK_THAT(v.output, Catch::Contains("FILE"));
  CHECK(run_hybridnav("no-such-command").status == 2);
}

TEST_CASE("validate exits 0 for the paper's files and 2 with located messages otherwise", "[cli]") {
  const CliOutcome ok = run_hybridnav(
      "validate scenarios/paper/example1.yaml scenarios/paper/example2.yaml "
      "scenarios/paper/example3.yaml scenarios/paper/experiment1.yaml "
      "scenarios/paper/experiment2.yaml scenarios/paper/experiment3.yaml");
  CHECK(ok.status == 0);
  CHECK_THAT(ok.output, Catch::Contains("example2.yaml: ok (3 robots"));
  const CliOutcome bad =
      run_hybridnav("validate scenarios/paper/example1.yaml tests/worlds/broken/several_errors.yaml");
  CHECK(bad.status == 2);
  CHECK_THAT(bad.output,
             Catch::Contains("several_errors.yaml:6:19: error: robots[1].y_m: expected a number, got 'up'"));
  CHECK_THAT(bad.output, Catch::Contains("several_errors.yaml:9:3: error: timing.duraton_s"));
  CHECK(run_hybridnav("validate /no/such/file.yaml").status == 2);
  // A file that parses but whose controller cannot be built is invalid too.
  const auto dir = scratch("validate");
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "bad_design.yaml") << "version: 1\n"
                                            "robots:\n  - {x_m: 0, y_m: 0, theta_rad: 0}\n"
                                            "patrol:\n  - {robots: [1], polynomials: [\"x - 1\", \"x - 2\"]}\n";
  const CliOutcome design = run_hybridnav("validate " + (dir / "bad_design.yaml").string());
  CHECK(design.status == 2);
  CHECK_THAT(design.output, Catch::Contains("appears empty"));
  CHECK(run_hybridnav("validate --schema-only " + (dir / "bad_design.yaml").string()).status == 0);
}

TEST_CASE("design prints the design and --json is machine-readable", "[cli]") {
  const CliOutcome text = run_hybridnav("design scenarios/paper/example3.yaml");
  CHECK(text.status == 0);
  CHECK_THAT(text.output, Catch::Contains("Lambda[2,2] = "));
  CHECK_THAT(text.output, Catch::Contains("jump condition at t = 0"));
  const CliOutcome json = run_hybridnav("design scenarios/paper/example1.yaml --json");
  REQUIRE(json.status == 0);
  const auto j = nlohmann::json::parse(json.output);
  CHECK(j["p"].size() == 8);
  CHECK(j["g"].size() == 8);
  CHECK(j["g"][0].empty());  // no freedom in Example 1
  CHECK(j["diagnostics"]["starts_in_jump_set"] == true);
}

TEST_CASE("run refuses bad input with exit 2 and writes nothing", "[cli]") {
  const auto out = scratch("bad-run");
  // An initial collision (robots 1 and 2 moved onto each other).
  const CliOutcome collide = run_hybridnav("run scenarios/paper/experiment2.yaml --out " + out.string() +
                                           " --set 'robots[2].x_m=-0.45' --quiet");
  CHECK(collide.status == 2);
  CHECK_THAT(collide.output, Catch::Contains("initial state is in collision: robots 1 and 2"));
  CHECK_FALSE(std::filesystem::exists(out));
  // Bodies that overlap in the physics world although the controller's points are apart: P 0.305 m
  // apart (threshold 0.3), robot 1 facing west and robot 2 east, so the axles are 0.105 m apart.
  // The robots are named without numbers, so only the 1-based numbers can match.
  const CliOutcome overlap = run_hybridnav(
      "run --set 'robots[1].x_m=0' --set 'robots[1].y_m=0' --set 'robots[1].theta_rad=pi'"
      " --set 'robots[2].x_m=0.305' --set 'robots[2].y_m=0' --set 'robots[2].theta_rad=0'"
      " --set robots[1].name=alice --set robots[2].name=bob --set robots[3].name=carol"
      " scenarios/paper/experiment2.yaml --quiet --out " +
      out.string());
  CHECK(overlap.status == 2);
  CHECK_THAT(overlap.output, Catch::Contains("robot 1 ('alice') and robot 2 ('bob')") && Catch::Contains("overlap") &&
                                 !Catch::Contains("robot 3") && !Catch::Contains("carol"));
  CHECK_FALSE(std::filesystem::exists(out));
  // A malformed override and an unknown mode.
  CHECK(
      run_hybridnav("run scenarios/paper/experiment2.yaml --out " + out.string() + " --set nonsense --quiet").status ==
      2);
  CHECK(run_hybridnav("run scenarios/paper/experiment2.yaml --out " + out.string() + " --mode warp --quiet").status ==
        2);
  // A non-empty output folder without --force.
  std::filesystem::create_directories(out);
  { std::ofstream(out / "keep.txt") << "x"; }
  const CliOutcome busy = run_hybridnav("run scenarios/paper/example3.yaml --mode kinematic --out " + out.string() +
                                        " --set timing.duration_s=1 --quiet");
  CHECK(busy.status == 2);
  CHECK_THAT(busy.output, Catch::Contains("not empty"));
  CHECK(run_hybridnav("run scenarios/paper/example3.yaml --mode kinematic --out " + out.string() +
                      " --set timing.duration_s=1 --force --quiet")
            .status == 0);
  CHECK(std::filesystem::exists(out / "summary.json"));
}

TEST_CASE("a run that fails inside exits 1 and keeps its outputs", "[cli]") {
  const auto out = scratch("failed-run");
  // Zero dwell time and a b_min that empties Xi: a Zeno burst stops the run with a reason.
  const CliOutcome o =
      run_hybridnav("run scenarios/paper/example2.yaml --mode kinematic --out " + out.string() +
                    " --set controller.b_min=0.2 --set controller.dwell_time_s=0 --set timing.duration_s=30");
  CHECK(o.status == 1);
  CHECK_THAT(o.output, Catch::Contains("Zeno"));
  std::ifstream in(out / "summary.json");
  const auto j = nlohmann::json::parse(in);
  CHECK(j["status"] == "failed");
  CHECK_THAT(j["error"].get<std::string>(), Catch::Contains("dwell_time_s"));
  CHECK(j["sim_time_s"].get<double>() > 15.0);
  CHECK(std::filesystem::file_size(out / "trajectory.csv") > 1000);
}

TEST_CASE("design --suggest prints settings that, pasted with tuning: manual, run exactly as tuning: auto", "[cli]") {
  // formation10 (b of the team, the slide) and swap10 (b per group, the swirl, no chi).
  for (const std::string name : {"formation10", "swap10"}) {
    INFO(name);
    const std::string file = "scenarios/scaling/" + name + ".yaml";
    const CliOutcome design = run_hybridnav("design " + file + " --suggest");
    REQUIRE(design.status == 0);
    const auto start = design.output.find("controller:\n");
    const auto end = design.output.find("\nwhy:\n");
    REQUIRE(start != std::string::npos);
    REQUIRE(end != std::string::npos);
    const std::string block = design.output.substr(start, end - start);
    // Point targets (swap10) get rate_bounded, patrols barrier_bounded (docs/controller.md).
    CHECK_THAT(block, Catch::Contains(name == "swap10" ? "velocity_scaling: rate_bounded"
                                                       : "velocity_scaling: barrier_bounded"));
    CHECK_THAT(block, Catch::Contains("local_barrier: {scope: "));
    // The scenario with its controller block replaced by the suggestion and tuning: manual.
    std::string text = hybridnav::test::read_text(file);
    const std::string original = "controller:\n  barrier: local\n  tuning: auto\n";
    const auto at = text.find(original);
    REQUIRE(at != std::string::npos);
    text.replace(at, original.size(), block + "  tuning: manual\n");
    const auto dir = scratch("suggest-" + name);
    std::filesystem::create_directories(dir);
    const auto manual_file = dir / "manual.yaml";
    std::ofstream(manual_file) << text;
    const std::string common =
        " --mode kinematic --set timing.duration_s=20 --set 'snapshots.times_s=[]' --quiet --out ";
    REQUIRE(run_hybridnav("run " + file + common + (dir / "auto").string()).status == 0);
    const CliOutcome manual = run_hybridnav("run " + manual_file.string() + common + (dir / "manual").string());
    INFO(manual.output);
    REQUIRE(manual.status == 0);
    CHECK(hybridnav::test::read_text(dir / "auto" / "trajectory.csv") ==
          hybridnav::test::read_text(dir / "manual" / "trajectory.csv"));
  }
}
