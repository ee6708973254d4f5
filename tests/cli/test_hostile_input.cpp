// Hostile input (issue 15): seeded fuzzing of the paper scenarios, one test per finding of the
// attack (bounded exact work, located errors, no non-finite values, refused command lines), and
// kill tests of a single run (its folder is absent or complete) and of --force (user files stay).

#include "cli_test_support.hpp"
#include "scenario_mutator.hpp"
#include "test_files.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>

using namespace hybridnav;
namespace fs = std::filesystem;

using hybridnav::test::CliOutcome;
using hybridnav::test::run_hybridnav;

namespace {

fs::path scratch(const std::string& name) {
  const auto dir = fs::temp_directory_path() / ("hybridnav-hostile-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

using hybridnav::test::read_text;

// The diagnostics of loading text (empty when it loads).
std::vector<worlds::ScenarioDiagnostic> load_errors(const std::string& text,
                                                    const std::vector<worlds::ScenarioOverride>& sets = {}) {
  try {
    worlds::load_scenario_text(text, "t.yaml", sets);
  } catch (const worlds::ScenarioError& e) {
    return e.diagnostics();
  }
  return {};
}

// The errors of validating text as `hybridnav validate` does, joined; "" when valid.
std::string validate_errors(const std::string& text, const std::vector<worlds::ScenarioOverride>& sets = {}) {
  const fuzz::Verdict v = fuzz::validate_mutant(fuzz::Mutant{text, sets, ""}, "t.yaml");
  for (const auto& u : v.unlocated) FAIL_CHECK("unlocated: " << u);
  return v.valid ? std::string() : v.first_error;
}

// A three-robot scenario with the given formation polynomials (and a patrol of robot 1).
std::string three_robots(const std::string& formation) {
  return "version: 1\n"
         "robots:\n"
         "  - {x_m: -0.5, y_m: 0.0, theta_rad: 0}\n"
         "  - {x_m: 0.0, y_m: 0.5, theta_rad: 0}\n"
         "  - {x_m: 0.5, y_m: 0.0, theta_rad: 0}\n"
         "formation: [\"" +
         formation + "\"]\n";
}

std::string one_robot(const std::string& extra, const std::string& patrol = "x^2 + y^2 - 0.25") {
  return "version: 1\n"
         "robots:\n"
         "  - {name: a, x_m: 0.3, y_m: 0.1, theta_rad: 0}\n"
         "patrol:\n"
         "  - {robots: [1], polynomials: [\"" +
         patrol + "\"]}\n" + extra;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST_CASE("fuzzing: 2000 seeded mutants of the paper scenarios validate quickly with located errors", "[hostile]") {
  fuzz::ScenarioMutator mutator(fuzz::paper_scenarios(HYBRIDNAV_SOURCE_DIR), 15);
  std::size_t valid = 0;
  double slowest = 0.0;
  std::string slowest_what;
  for (int i = 0; i < 2000; ++i) {
    const fuzz::Mutant m = mutator.next();
    const fuzz::Verdict v = fuzz::validate_mutant(m);
    if (v.valid) ++valid;
    if (v.seconds > slowest) {
      slowest = v.seconds;
      slowest_what = m.what;
    }
    INFO("mutant " << i << ": " << m.what);
    CHECK(v.seconds < 2.0);
    for (const auto& u : v.unlocated) FAIL_CHECK("unlocated error: " << u);
  }
  INFO("slowest " << slowest << " s: " << slowest_what);
  // Both outcomes occur: the mutants are neither all broken nor all harmless.
  CHECK(valid > 50);
  CHECK(valid < 1900);
}

TEST_CASE("exact work is bounded: large expansions are refused quickly, naming the polynomial", "[hostile]") {
  const auto t0 = std::chrono::steady_clock::now();
  // 3,002 terms: over the loader's term limit (the design took over 300 s).
  CHECK_THAT(validate_errors(three_robots("(x1 + y1 + x2 + y2 + x3 + y3 + 1)^8 - 1")),
             Catch::Contains("3002 terms once expanded; at most 2000"));
  // 1,715 terms, degree 7: inside the loader's limits, over the design's work limit.
  CHECK_THAT(validate_errors(three_robots("(x1 + y1 + x2 + y2 + x3 + y3 + 1)^7 - 1")),
             Catch::Contains("term products of rational arithmetic, more than the limit"));
  CHECK_THAT(validate_errors(three_robots("(x1 + y1 + x2 + y2 + x3 + y3 + 1)^7 - 1")),
             Catch::Contains("formation 1 (1715 terms, degree 7)"));
  // 461 terms, degree 5: about 6.6e6 estimated products (4.5 s of exact arithmetic), refused; 210
  // terms, degree 4 (1.2e6, 0.6 s) is designed.
  CHECK_THAT(validate_errors(three_robots("(x1 + y1 + x2 + y2 + x3 + y3 + 1)^5 - 1")),
             Catch::Contains("more than the limit 3e+06"));
  CHECK(validate_errors(three_robots("(x1 + y1 + x2 + y2 + x3 + y3 + 1)^4 - 1")).empty());
  // Degree 50 and 64.
  CHECK_THAT(validate_errors(three_robots("(x1 - x2)^50 - 1")), Catch::Contains("total degree 50; at most 32"));
  CHECK_THAT(validate_errors(one_robot("", "(x + y + 1)^64")), Catch::Contains("terms once expanded"));
  CHECK_THAT(validate_errors(one_robot("", "x^64 + y^2 - 1")), Catch::Contains("total degree 64; at most 32"));
  CHECK(seconds_since(t0) < 10.0);
}

TEST_CASE("constant towers are refused by the coefficient size bound", "[hostile]") {
  const auto t0 = std::chrono::steady_clock::now();
  const auto e = load_errors(one_robot("", "x^2 + y^2 - 1 + 0*((((1e4000)^64)^64)^64)"));
  REQUIRE(e.size() == 1);
  CHECK_THAT(e[0].message, Catch::Contains("coefficients too large (more than 16384 bits"));
  CHECK(e[0].location.line == 5);
  CHECK(seconds_since(t0) < 2.0);
}

TEST_CASE("coefficients beyond double range are refused at load time", "[hostile]") {
  for (const char* p : {"x - 1e309", "x - 1e4000", "x^2 + y^2 - 1/1e-400"}) {
    const auto e = load_errors(one_robot("", p));
    INFO(p);
    REQUIRE(e.size() == 1);
    CHECK(e[0].key_path == "patrol[1].polynomials[1]");
    CHECK_THAT(e[0].message, Catch::Contains("beyond the range of a double"));
    CHECK(e[0].location.line == 5);
  }
}

TEST_CASE("validate of 1000 robots on one circle succeeds and does not call V empty", "[hostile]") {
  std::string text =
      "version: 1\narena: {x_min_m: -80, x_max_m: 80, y_min_m: -80, y_max_m: 80}\n"
      "robot_defaults: {collision_radius_m: 0.1, lookahead_m: 0.1}\nrobots:\n";
  const int n = 1000;
  const double radius = 0.45 * n / (2 * M_PI);
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    char line[160];
    std::snprintf(line, sizeof line, "  - {x_m: %.4f, y_m: %.4f, theta_rad: %.4f}\n", (radius + 0.3) * std::cos(a),
                  (radius + 0.3) * std::sin(a), a + M_PI / 2);
    text += line;
  }
  char patrol[160];
  std::snprintf(patrol, sizeof patrol, "patrol:\n  - {robots: all, polynomials: [\"x^2 + y^2 - %.4f\"]}\n",
                radius * radius);
  text += patrol;
  text += "controller: {barrier: local}\n";
  CHECK(validate_errors(text).empty());
}

TEST_CASE("a step size that would take more than 1e8 steps is refused with its location", "[hostile]") {
  for (const char* k : {"kinematic: {max_step_s: 1e-12}\n", "kinematic: {max_step_s: 5e-324}\n",
                        "kinematic: {integrator: fixed_step, fixed_step_s: 1e-9}\n"}) {
    INFO(k);
    const auto e = load_errors(one_robot(k));
    REQUIRE(e.size() == 1);
    CHECK(e[0].location.line == 6);
    CHECK_THAT(e[0].message, Catch::Contains("a run takes at most 1e8"));
  }
  const auto e =
      load_errors(one_robot("timing: {duration_s: 100000, physics_dt_s: 0.0000001, control_period_s: 0.01}\n"));
  REQUIRE(!e.empty());
  CHECK_THAT(e.back().message, Catch::Contains("physics steps; a run takes at most 1e8"));
}

TEST_CASE("validate refuses /dev/zero and a folder, with the reason", "[hostile]") {
  const CliOutcome zero = run_hybridnav("validate /dev/zero");
  CHECK(zero.status == 2);
  CHECK_THAT(zero.output, Catch::Contains("/dev/zero: error: the file is larger than 16 MiB"));
  const CliOutcome folder = run_hybridnav("validate scenarios");
  CHECK(folder.status == 2);
  CHECK_THAT(folder.output, Catch::Contains("scenarios: error: is a folder, not a scenario file"));
}

TEST_CASE("the physics checks are located: arena, obstacles, robots, caster, patches", "[hostile]") {
  SECTION("a robot outside the arena, at its x_m, saying P and the axle") {
    const auto e = load_errors(one_robot("arena: {x_min_m: -0.3, x_max_m: 0.25, y_min_m: -1, y_max_m: 1}\n"));
    REQUIRE(e.size() == 1);
    CHECK(e[0].key_path == "robots[1].x_m");
    CHECK(e[0].location.line == 3);
    CHECK_THAT(e[0].message,
               Catch::Contains("robot 1 ('a'): its chassis (radius 0.055 m) around the wheel axle at (0.2, 0.1)"));
    CHECK_THAT(e[0].message, Catch::Contains("(P at (0.3, 0.1) minus the look-ahead 0.1 m"));
  }
  SECTION("two robots overlapping") {
    const std::string text =
        "version: 1\nrobots:\n  - {x_m: 0, y_m: 0, theta_rad: 0}\n  - {x_m: 0.05, y_m: 0.01, theta_rad: 0}\n"
        "patrol:\n  - {robots: all, polynomials: [\"x^2 + y^2 - 0.25\"]}\n";
    const auto e = load_errors(text);
    REQUIRE(e.size() == 1);
    CHECK(e[0].key_path == "robots[2]");
    CHECK(e[0].location.line == 4);
    CHECK_THAT(e[0].message, Catch::Contains("robot 1 and robot 2: their chassis around the wheel axles"));
  }
  SECTION("a robot on an obstacle body") {
    const auto e =
        load_errors(one_robot("obstacles:\n  - {name: rock, boundary: \"(x - 0.2)^2 + y^2 - 0.01\", "
                              "geometry: {type: disc, center_m: [0.2, 0.1], radius_m: 0.1}}\n"));
    REQUIRE(e.size() == 1);
    CHECK(e[0].key_path == "robots[1]");
    CHECK_THAT(e[0].message, Catch::Contains("overlaps the body of obstacle 'rock' (obstacles[1])"));
  }
  SECTION("a caster outside the chassis, at robot_defaults once") {
    const std::string text =
        "version: 1\nrobot_defaults:\n  body: {caster_offset_m: -0.06}\nrobots:\n"
        "  - {x_m: 0, y_m: 0, theta_rad: 0}\n  - {x_m: 0.5, y_m: 0, theta_rad: 0}\n"
        "patrol:\n  - {robots: all, polynomials: [\"x^2 + y^2 - 0.25\"]}\n";
    const auto e = load_errors(text);
    REQUIRE(e.size() == 1);
    CHECK(e[0].key_path == "robot_defaults.body.caster_offset_m");
    CHECK(e[0].location.line == 3);
    CHECK_THAT(e[0].message, Catch::Contains("the caster sphere must lie within the chassis footprint"));
  }
  SECTION("patches: friction and overlap") {
    const auto e =
        load_errors(one_robot("ground:\n  patches:\n"
                              "    - {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 1, wheel_friction: 20}\n"
                              "    - {x_min_m: 0.5, x_max_m: 2, y_min_m: 0.5, y_max_m: 2, wheel_friction: 0.5}\n"));
    // The friction is a range of the field table, refused as the file is read; the overlap is a
    // check across patches, made once everything read cleanly.
    REQUIRE(e.size() == 1);
    CHECK(e[0].key_path == "ground.patches[1].wheel_friction");
    CHECK(e[0].location.line == 8);
    CHECK(e[0].message == "must be at most 10 (Bullet's friction cap), got 20.0");
    const auto overlap =
        load_errors(one_robot("ground:\n  patches:\n"
                              "    - {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 1, wheel_friction: 2}\n"
                              "    - {x_min_m: 0.5, x_max_m: 2, y_min_m: 0.5, y_max_m: 2, wheel_friction: 0.5}\n"));
    REQUIRE(overlap.size() == 1);
    CHECK(overlap[0].key_path == "ground.patches[2]");
    CHECK_THAT(overlap[0].message, Catch::Contains("overlaps ground.patches[1]"));
  }
  SECTION("ground.wheel_friction = 20 through validate") {
    const fs::path dir = scratch("friction");
    std::ofstream(dir / "f.yaml") << one_robot("ground: {wheel_friction: 20}\n");
    const CliOutcome o = run_hybridnav("validate " + (dir / "f.yaml").string());
    CHECK(o.status == 2);
    CHECK_THAT(o.output, Catch::Contains("f.yaml:6:26: error: ground.wheel_friction: must be at most 10"));
    const CliOutcome run = run_hybridnav("run " + (dir / "f.yaml").string() + " --out " + (dir / "out").string() +
                                         " --set ground.wheel_friction=30");
    CHECK(run.status == 2);
    CHECK_THAT(run.output,
               Catch::Contains("--set 'ground.wheel_friction=30': error: ground.wheel_friction: must be at most 10"));
    CHECK(!fs::exists(dir / "out"));
  }
}

TEST_CASE("override errors point at the --set, not at a line of the file", "[hostile]") {
  const std::string text = "# a comment\n" + one_robot("");
  auto e = load_errors(text, {{"timing.duration_s", "-1"}});
  REQUIRE(e.size() == 1);
  CHECK(e[0].location.file == "--set 'timing.duration_s=-1'");
  CHECK(e[0].location.line == 0);
  CHECK(e[0].format() == "--set 'timing.duration_s=-1': error: timing.duration_s: must be positive, got -1.0");
  e = load_errors(text, {{"patrol[1].polynomials[1]", "x^2 + (y"}});
  REQUIRE(e.size() == 1);
  CHECK(e[0].location.file == "--set 'patrol[1].polynomials[1]=x^2 + (y'");
  e = load_errors(text, {{"timing.duraton_s", "3"}});
  REQUIRE(e.size() == 1);
  CHECK(e[0].location.file == "--set 'timing.duraton_s=3'");
  CHECK_THAT(e[0].message, Catch::Contains("did you mean 'duration_s'"));
  e = load_errors(text, {{"robots[7].x_m", "3"}});
  REQUIRE(e.size() == 1);
  CHECK(e[0].location.file == "--set 'robots[7].x_m=3'");
  // The moved physics checks too.
  e = load_errors(text, {{"robots[1].x_m", "40"}});
  REQUIRE(e.size() == 1);
  CHECK(e[0].location.file == "--set 'robots[1].x_m=40'");
}

TEST_CASE("small messages: leading zeros of an exponent, a time just past the end", "[hostile]") {
  auto e = load_errors(one_robot("", "x^00000000065 + y^2 - 1"));
  REQUIRE(e.size() == 1);
  CHECK_THAT(e[0].message, Catch::Contains("exponent 65 exceeds the limit 64"));
  CHECK(load_errors(one_robot("", "x^0000000002 + y^2 - 0.25")).empty());
  const fs::path dir = scratch("render-at");
  REQUIRE(run_hybridnav("run scenarios/paper/example3.yaml --mode kinematic --quiet --set timing.duration_s=5 --out " +
                        (dir / "run").string())
              .status == 0);
  const CliOutcome at = run_hybridnav("render " + (dir / "run").string() + " --at 5.0000001");
  CHECK(at.status == 2);
  CHECK_THAT(at.output, Catch::Contains("time 5.0000001 s is outside the run"));
}

TEST_CASE("non-finite angles and invalid UTF-8 are refused with their location", "[hostile]") {
  for (const char* theta : {"nan*pi", "1e308*pi", "pi/1e-320"}) {
    INFO(theta);
    const std::string text = "version: 1\nrobots:\n  - {x_m: 0.3, y_m: 0.1, theta_rad: \"" + std::string(theta) +
                             "\"}\npatrol:\n  - {robots: [1], polynomials: [\"x^2 + y^2 - 0.25\"]}\n";
    const auto e = load_errors(text);
    REQUIRE(e.size() == 1);
    CHECK(e[0].key_path == "robots[1].theta_rad");
    CHECK(e[0].location.line == 3);
    CHECK_THAT(e[0].message, Catch::Contains("is not a finite number"));
  }
  const std::string bad = "version: 1\nname: \"robot \xff team\"\n" + one_robot("").substr(11);
  const auto e = load_errors(bad);
  REQUIRE(e.size() == 1);
  CHECK(e[0].location.line == 2);
  CHECK(e[0].location.column == 14);
  CHECK_THAT(e[0].message, Catch::Contains("invalid UTF-8 (byte 0xff)"));
}

TEST_CASE("command lines: seeds out of range, a NaN time limit, image sizes that cannot be drawn", "[hostile]") {
  const fs::path dir = scratch("cli");
  for (const char* seed : {"-1", "18446744073709551616", "1.5"}) {
    const CliOutcome o = run_hybridnav("sweep scenarios/paper/example3.yaml --runs 1 --seed " + std::string(seed) +
                                       " --mode kinematic --out " + (dir / "sweep").string());
    INFO(seed);
    CHECK(o.status == 2);
    CHECK_THAT(o.output, Catch::Contains("expected an integer from 0 to 18446744073709551615"));
  }
  CHECK(!fs::exists(dir / "sweep"));
  for (const char* limit : {"nan", "inf", "-1"}) {
    const CliOutcome o = run_hybridnav("run scenarios/paper/example3.yaml --mode kinematic --time-limit " +
                                       std::string(limit) + " --out " + (dir / "run").string());
    INFO(limit);
    CHECK(o.status == 2);
    CHECK_THAT(o.output, Catch::Contains("expected a finite number >= 0"));
  }
  CHECK(!fs::exists(dir / "run"));
  REQUIRE(run_hybridnav("run scenarios/paper/example3.yaml --mode kinematic --quiet --set timing.duration_s=1 --out " +
                        (dir / "run").string())
              .status == 0);
  for (const char* size : {"1x1", "16x16", "31x200", "16384x16384"}) {
    const CliOutcome o = run_hybridnav("render " + (dir / "run").string() + " --overview --size " + size);
    INFO(size);
    CHECK(o.status == 2);
    CHECK_THAT(o.output, Catch::Contains("cannot draw"));
  }
  CHECK(!fs::exists(dir / "run" / "overview.png"));
}

TEST_CASE("merge refuses a summary whose status is not a run status", "[hostile]") {
  const fs::path dir = scratch("merge");
  REQUIRE(run_hybridnav("sweep scenarios/paper/example3.yaml --runs 2 --seed 1 --mode kinematic --quiet "
                        "--set timing.duration_s=1 --out " +
                        (dir / "c").string())
              .status == 0);
  const fs::path summary = dir / "c" / "runs" / "000000" / "summary.json";
  nlohmann::json j = nlohmann::json::parse(read_text(summary));
  j["status"] = "victorious";
  std::ofstream(summary) << j.dump(1);
  const CliOutcome o = run_hybridnav("merge " + (dir / "c").string() + " --out " + (dir / "m").string());
  CHECK(o.status == 2);
  CHECK_THAT(o.output, Catch::Contains("is not a run status"));
}

TEST_CASE("run and sweep with --force remove only what hybridnav wrote, and say so", "[hostile]") {
  const fs::path dir = scratch("force");
  const fs::path out = dir / "run";
  const std::string run =
      "run scenarios/paper/example3.yaml --mode kinematic --set timing.duration_s=1 "
      "--set snapshots.times_s=[0,1] --out " +
      out.string();
  REQUIRE(run_hybridnav(run).status == 0);
  REQUIRE(fs::exists(out / "snapshots" / "t_001.00.png"));
  std::ofstream(out / "notes.txt") << "mine";
  std::ofstream(out / "snapshots" / "my_sketch.png") << "mine";
  fs::create_directories(out / "frames");
  std::ofstream(out / "frames" / "draft.txt") << "mine";
  CHECK(run_hybridnav(run).status == 2);  // not empty: refused without --force
  const CliOutcome forced = run_hybridnav(run + " --force");
  REQUIRE(forced.status == 0);
  CHECK_THAT(forced.output, Catch::Contains("--force replaced"));
  CHECK_THAT(forced.output, Catch::Contains("snapshots/t_000.00.png"));
  CHECK(read_text(out / "notes.txt") == "mine");
  CHECK(read_text(out / "snapshots" / "my_sketch.png") == "mine");
  CHECK(read_text(out / "frames" / "draft.txt") == "mine");
  CHECK(fs::exists(out / "summary.json"));
  CHECK(fs::exists(out / "snapshots" / "t_001.00.png"));

  // sweep --force over another campaign keeps a user's files under runs/.
  const fs::path c = dir / "campaign";
  const std::string sweep =
      "sweep scenarios/paper/example3.yaml --runs 1 --mode kinematic --quiet "
      "--set timing.duration_s=1 --out " +
      c.string();
  REQUIRE(run_hybridnav(sweep + " --seed 1").status == 0);
  std::ofstream(c / "runs" / "README.txt") << "mine";
  fs::create_directories(c / "runs" / "analysis");
  std::ofstream(c / "runs" / "analysis" / "fit.py") << "mine";
  const CliOutcome swept = run_hybridnav(sweep + " --seed 2 --force");
  REQUIRE(swept.status == 0);
  CHECK_THAT(swept.output, Catch::Contains("--force discarded another campaign") && Catch::Contains("runs/000000/"));
  CHECK(read_text(c / "runs" / "README.txt") == "mine");
  CHECK(read_text(c / "runs" / "analysis" / "fit.py") == "mine");
  CHECK(nlohmann::json::parse(read_text(c / "runs" / "000000" / "summary.json"))["seed"] != nullptr);
}

TEST_CASE("kill tests: a single run killed at random moments leaves its folder absent or complete", "[hostile]") {
  const fs::path dir = scratch("kill");
  std::mt19937_64 rng(15);
  std::uniform_int_distribution<int> delay_ms(20, 600);
  for (int k = 0; k < 5; ++k) {
    const fs::path out = dir / ("run" + std::to_string(k));
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      const std::string o = out.string();
      const std::string scenario = std::string(HYBRIDNAV_SOURCE_DIR) + "/scenarios/paper/experiment2.yaml";
      ::execl(HYBRIDNAV_BINARY, HYBRIDNAV_BINARY, "run", scenario.c_str(), "--quiet", "--set", "timing.duration_s=2",
              "--out", o.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    INFO("kill " << k);
    if (fs::exists(out)) {
      // Complete: every output, and a summary that reads.
      for (const char* f : {"summary.json", "trajectory.csv", "events.csv", "scenario.yaml"})
        CHECK(fs::exists(out / f));
      CHECK_NOTHROW(nlohmann::json::parse(read_text(out / "summary.json")));
    }
    // A rerun (no --force needed when the killed run left nothing) completes.
    if (!fs::exists(out)) {
      CHECK(run_hybridnav("run scenarios/paper/experiment2.yaml --quiet --set timing.duration_s=0.2 --out " +
                          out.string())
                .status == 0);
    }
    // The killed run's staging folder is gone (renamed into place, or removed by the rerun).
    for (const auto& e : fs::directory_iterator(dir)) {
      CHECK_FALSE(e.path().filename().string().starts_with(out.filename().string() + ".tmp."));
    }
  }
}
