// The kinematic mode: the output contract, the paper's Examples 1-3, step-size convergence, bad
// input.

#include "engine/run_folder.hpp"
#include "engine/run_output.hpp"
#include "engine_test_support.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>

using namespace hybridnav;
using namespace hybridnav::test;

namespace {

nlohmann::json summary_of(const std::filesystem::path& dir) {
  return nlohmann::json::parse(read_text(dir / "summary.json"));
}

double laps_of(const nlohmann::json& s, std::size_t robot) { return std::abs(s["laps"][robot].get<double>()); }

}  // namespace

TEST_CASE("a kinematic run writes the output contract", "[kinematic][outputs]") {
  const auto out = fresh_dir("contract");
  const worlds::Scenario s = load("example3.yaml", {"timing.duration_s=5"});
  const engine::RunResult r = run(s, engine::RunMode::Kinematic, out);
  REQUIRE(r.ok);
  for (const char* f : {"summary.json", "trajectory.csv", "events.csv", "scenario.yaml"}) {
    CHECK(std::filesystem::exists(out / f));
  }
  const nlohmann::json j = summary_of(out);
  for (const char* key : {"scenario", "mode", "seed", "sim_time_s", "wall_time_s", "real_time_factor", "robots",
                          "jumps", "min_pair_distance_m", "min_pair_margin_m", "min_obstacle_clearance_m", "collisions",
                          "final_V", "converged", "time_to_converge_s"}) {
    CAPTURE(key);
    CHECK(j.contains(key));
  }
  CHECK(j["mode"] == "kinematic");
  CHECK(j["scenario"] == "example3");
  CHECK(j["robots"] == 3);
  CHECK(j["sim_time_s"].get<double>() == Approx(5.0));
  CHECK(j["jumps"].is_array());
  // The workspace bounds are lines: their clearances are distances, labelled as such.
  for (const auto& c : j["obstacle_clearance"]) CHECK(c["kind"] == "distance_m");
  const Csv t = read_csv(out / "trajectory.csv");
  CHECK(t.header == std::vector<std::string>{"t_s", "robot", "x_m", "y_m", "theta_rad", "v_mps", "omega_radps"});
  // Samples every 0.1 s from 0 to 5 s, one row per robot.
  CHECK(t.rows.size() == 51 * 3);
  CHECK(t.rows.front()[0] == "0");
  CHECK(t.rows.back()[0] == "5");
  CHECK(std::stod(t.rows[0][2]) == -1.0);  // robot 1 starts at x = -1
  const Csv e = read_csv(out / "events.csv");
  CHECK(e.header == std::vector<std::string>{"t_s", "kind", "detail"});
  // No NaN or infinity in any file, and the resolved scenario loads back.
  for (const char* f : {"summary.json", "trajectory.csv", "events.csv", "scenario.yaml"}) {
    const std::string text = read_text(out / f);
    CHECK(text.find("nan") == std::string::npos);
    CHECK(text.find("inf") == std::string::npos);
  }
  const worlds::Scenario back = worlds::load_scenario_file((out / "scenario.yaml").string());
  CHECK(back.timing.duration_s == 5.0);
  CHECK(back.robots.size() == 3);
}

TEST_CASE("the output folder is refused when not empty, unless forced", "[kinematic][outputs]") {
  const auto out = fresh_dir("force");
  std::filesystem::create_directories(out);
  { std::ofstream(out / "notes.txt") << "mine"; }
  CHECK_THROWS_WITH(engine::prepare_run_directory(out, false), Catch::Contains("is not empty"));
  // --force into a user's folder holding none of a run's files: the run goes in beside them.
  engine::prepare_run_directory(out, true);
  CHECK(engine::is_hybridnav_run_folder(out));
  { std::ofstream(out / "summary.json") << "old"; }
  engine::prepare_run_directory(out, true);
  CHECK_FALSE(std::filesystem::exists(out / "summary.json"));  // a previous run's output is replaced
  CHECK(std::filesystem::exists(out / "notes.txt"));           // anything else is left alone
  // A fresh or empty folder is fine without force.
  const auto empty = fresh_dir("force-empty");
  std::filesystem::create_directories(empty);
  CHECK_NOTHROW(engine::prepare_run_directory(empty, false));
}

TEST_CASE("force: replaces nothing in a folder hybridnav did not make", "[kinematic][outputs]") {
  const auto out = fresh_dir("force-foreign");
  std::filesystem::create_directories(out);
  { std::ofstream(out / "summary.json") << "the user's own"; }
  CHECK_THROWS_WITH(engine::prepare_run_directory(out, true),
                    Catch::Contains("was not made by hybridnav") && Catch::Contains("summary.json"));
  CHECK(read_text(out / "summary.json") == "the user's own");
  CHECK(engine::remove_run_outputs(out).empty());
  CHECK(std::filesystem::exists(out / "summary.json"));
}

TEST_CASE("Example 1: the robots reach their targets without collisions", "[kinematic][paper]") {
  // The initial state is mirror-symmetric about x = 0: robot 2 is moved up by 1 mm to break the
  // symmetry deliberately (docs/paper-reproduction.md), instead of waiting for round-off.
  const auto out = fresh_dir("example1");
  const worlds::Scenario s = load("example1.yaml", {"robots[2].y_m=0.001", "timing.duration_s=1500"});
  const engine::RunResult r = run(s, engine::RunMode::Kinematic, out);
  REQUIRE(r.ok);
  const nlohmann::json j = summary_of(out);
  CHECK(j["collisions"] == 0);
  CHECK(j["converged"] == true);
  CHECK(j["final_V"].get<double>() < 1e-12);
  CHECK(j["min_pair_margin_m"].get<double>() > 0.0);
  CHECK(j["min_obstacle_clearance_m"].get<double>() > 0.0);
  // The jump condition holds at t = 0 already (the paper's first jump is at 9.4818e-4 s).
  REQUIRE(j["jumps"].size() >= 1);
  CHECK(j["jumps"][0]["t_s"].get<double>() == 0.0);
  const auto pos = final_positions(read_csv(out / "trajectory.csv"));
  const double targets[4][2] = {{-1, -0.5}, {1, 0.5}, {-1, 0.5}, {1, -0.5}};
  for (int i = 0; i < 4; ++i) {
    CHECK(pos.at(i + 1).first == Approx(targets[i][0]).margin(1e-4));
    CHECK(pos.at(i + 1).second == Approx(targets[i][1]).margin(1e-4));
  }
}

TEST_CASE("Example 2: the robots reach the curve and patrol it, unit-speed chi keeps them going",
          "[kinematic][paper]") {
  const auto out = fresh_dir("example2");
  const worlds::Scenario s = load("example2.yaml");
  REQUIRE(run(s, engine::RunMode::Kinematic, out).ok);
  const nlohmann::json j = summary_of(out);
  CHECK(j["collisions"] == 0);
  CHECK(j["min_pair_margin_m"].get<double>() > 0.0);
  CHECK(j["final_V"].get<double>() < 1e-3);                        // on the curve to within millimetres
  for (std::size_t i = 0; i < 3; ++i) CHECK(laps_of(j, i) > 0.2);  // each moves along it
  // With unit-speed chi they do not queue up: sustained patrol, wider spacing.
  const auto out_u = fresh_dir("example2-unit");
  const worlds::Scenario su = load("example2.yaml", {"controller.chi_mode=unit_speed"});
  REQUIRE(run(su, engine::RunMode::Kinematic, out_u).ok);
  const nlohmann::json ju = summary_of(out_u);
  CHECK(ju["collisions"] == 0);
  CHECK(ju["converged"] == true);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(std::abs(ju["laps_per_minute"][i].get<double>()) > 1.0);
    CHECK(laps_of(ju, i) > 3 * laps_of(j, i));
  }
  CHECK(ju["min_pair_distance_m"].get<double>() > j["min_pair_distance_m"].get<double>());
}

TEST_CASE("a frozen patrol is reported as a stall, not left silent", "[kinematic][paper][diagnostics]") {
  // With a constant chi the queue of Example 2 slows below 0.1 mm/s after about 265 s.
  auto stall_events = [](const std::filesystem::path& dir) {
    std::size_t n = 0;
    for (const auto& row : read_csv(dir / "events.csv").rows) n += row[1] == "stall" ? 1 : 0;
    return n;
  };
  const auto out = fresh_dir("stall");
  REQUIRE(run(load("example2.yaml", {"timing.duration_s=600"}), engine::RunMode::Kinematic, out).ok);
  CHECK(stall_events(out) == 1);
  CHECK_THAT(read_text(out / "events.csv"), Catch::Contains("try controller.chi_mode: unit_speed"));
  const auto out_u = fresh_dir("stall-unit");
  REQUIRE(run(load("example2.yaml", {"timing.duration_s=600", "controller.chi_mode=unit_speed"}),
              engine::RunMode::Kinematic, out_u)
              .ok);
  CHECK(stall_events(out_u) == 0);
}

TEST_CASE("Example 3: the leader patrols the circle with the followers at 0.5", "[kinematic][paper]") {
  const auto out = fresh_dir("example3");
  const worlds::Scenario s = load("example3.yaml");
  REQUIRE(run(s, engine::RunMode::Kinematic, out).ok);
  const nlohmann::json j = summary_of(out);
  CHECK(j["collisions"] == 0);
  CHECK(j["jump_count"] == 0);  // as in the paper: k never changes
  CHECK(laps_of(j, 0) > 1.0);
  const auto pos = final_positions(read_csv(out / "trajectory.csv"));
  const auto [x1, y1] = pos.at(1);
  // V < 1e-4 still leaves the leader about 1 cm outside the circle after 400 s: the approach
  // is slow (docs/paper-reproduction.md), and the verdict in metres says so: not converged.
  const double r = std::hypot(x1, y1), radius = std::sqrt(1.0 / 8.0);
  CHECK(r == Approx(radius).margin(0.015));
  CHECK(j["final_V"].get<double>() < 1e-4);
  CHECK(j["converged"] == false);
  CHECK(j["target_distance_m"][0].get<double>() == Approx(std::abs(r * r - radius * radius) / (2 * r)).epsilon(1e-6));
  CHECK(j["final_target_distance_m"].get<double>() > 0.005);
  for (int f : {2, 3}) CHECK(std::hypot(pos.at(f).first - x1, pos.at(f).second - y1) == Approx(0.5).margin(0.002));
}

TEST_CASE("the fixed-step scheme converges to the adaptive solution", "[kinematic][integrator]") {
  std::map<int, std::pair<double, double>> finals[3];
  const char* variants[3][2] = {{"kinematic.integrator=adaptive", "kinematic.rel_tol=1e-10"},
                                {"kinematic.integrator=fixed_step", "kinematic.fixed_step_s=0.002"},
                                {"kinematic.integrator=fixed_step", "kinematic.fixed_step_s=0.001"}};
  for (int v = 0; v < 3; ++v) {
    const auto out = fresh_dir("steps" + std::to_string(v));
    const worlds::Scenario s = load("example3.yaml", {"timing.duration_s=20", variants[v][0], variants[v][1]});
    REQUIRE(run(s, engine::RunMode::Kinematic, out).ok);
    finals[v] = final_positions(read_csv(out / "trajectory.csv"));
  }
  double err_coarse = 0.0, err_fine = 0.0;
  for (int i = 1; i <= 3; ++i) {
    err_coarse = std::max(
        err_coarse, std::hypot(finals[1][i].first - finals[0][i].first, finals[1][i].second - finals[0][i].second));
    err_fine = std::max(err_fine,
                        std::hypot(finals[2][i].first - finals[0][i].first, finals[2][i].second - finals[0][i].second));
  }
  CHECK(err_fine < 1e-6);
  CHECK(err_fine <= err_coarse);
}

TEST_CASE("the unicycle kinematic model follows the same paths as the points", "[kinematic][unicycle]") {
  // Uniform scaling changes only the speed along the paths (Section 5): the unicycle's P visits
  // the positions the ideal point visits.
  const auto out_p = fresh_dir("path-point");
  const auto out_u = fresh_dir("path-unicycle");
  REQUIRE(run(load("example3.yaml", {"timing.duration_s=20", "timing.output_period_s=0.002"}),
              engine::RunMode::Kinematic, out_p)
              .ok);
  REQUIRE(run(load("experiment3.yaml", {"timing.duration_s=60"}), engine::RunMode::Kinematic, out_u).ok);
  const Csv tp = read_csv(out_p / "trajectory.csv");
  const Csv tu = read_csv(out_u / "trajectory.csv");
  // Every unicycle sample of robot 2 lies near the point model's path of robot 2.
  std::vector<std::pair<double, double>> path;
  for (const auto& r : tp.rows) {
    if (r[1] == "2") path.emplace_back(std::stod(r[2]), std::stod(r[3]));
  }
  double worst = 0.0;
  const double end_x = path.back().first, end_y = path.back().second;
  for (const auto& r : tu.rows) {
    if (r[1] != "2") continue;
    const double x = std::stod(r[2]), y = std::stod(r[3]);
    if (std::hypot(x - end_x, y - end_y) < 0.05) break;  // past the end of the point run
    double best = 1e9;
    for (std::size_t i = 1; i < path.size(); ++i) {
      // Distance to the segment path[i-1] -> path[i].
      const double ax = path[i - 1].first, ay = path[i - 1].second;
      const double dx = path[i].first - ax, dy = path[i].second - ay;
      const double len2 = dx * dx + dy * dy;
      const double u = len2 > 0 ? std::clamp(((x - ax) * dx + (y - ay) * dy) / len2, 0.0, 1.0) : 0.0;
      best = std::min(best, std::hypot(x - ax - u * dx, y - ay - u * dy));
    }
    worst = std::max(worst, best);
  }
  CHECK(worst < 1e-3);
}

TEST_CASE("bad input gives a clear error before any run", "[kinematic][errors]") {
  const std::string base =
      "version: 1\n"
      "robots:\n"
      "  - {x_m: -0.5, y_m: 0, theta_rad: 0}\n"
      "  - {x_m: 0.5, y_m: 0, theta_rad: 0}\n";
  auto error_of = [](const std::string& text) -> std::string {
    try {
      const worlds::Scenario s = worlds::load_scenario_text(text, "bad.yaml");
      engine::build_controller(s);
    } catch (const worlds::ScenarioError& e) {
      return e.what();
    }
    return "";
  };
  // An infeasible target set: robot 1 at x = 1 and x = 2 at once.
  CHECK_THAT(error_of(base + "patrol:\n  - {robots: [1], polynomials: [\"x - 1\", \"x - 2\"]}\n"),
             Catch::Contains("appears empty"));
  // An empty V through the formation: robot 2 on a circle of radius 0.1 and 3 m from robot 1, which sits on another.
  CHECK_THAT(error_of(base + "patrol:\n  - {robots: [1, 2], polynomials: [\"x^2 + y^2 - 0.01\"]}\n"
                             "formation: [\"(x1 - x2)^2 + (y1 - y2)^2 - 9\"]\n"),
             Catch::Contains("appears empty"));
  // An initial state in collision: 0.2 apart with a pair threshold of 0.3.
  CHECK_THAT(
      error_of("version: 1\nrobots:\n  - {x_m: -0.1, y_m: 0, theta_rad: 0}\n  - {x_m: 0.1, y_m: 0, theta_rad: 0}\n"
               "patrol:\n  - {robots: [1, 2], polynomials: [\"x^2 + y^2 - 1\"]}\n"),
      Catch::Contains("initial state is in collision: robots 1 and 2"));
  // Explicit data that fail the identities: the message names the component and the residual.
  const std::string bad_explicit = base +
                                   "patrol:\n  - {robots: [1, 2], polynomials: [\"x - 1\"]}\n"
                                   "controller:\n  explicit:\n    f_b: [\"1 - x1\", \"0\", \"1 - x2\", \"0\"]\n"
                                   "    g: [[\"0\", \"0\"], [\"1\", \"0\"], [\"0\", \"0\"], [\"0\", \"x2\"]]\n"
                                   "    Lambda: [[\"2\", \"0\"], [\"0\", \"1\"]]\n";
  const std::string msg = error_of(bad_explicit);
  CHECK_THAT(msg, Catch::Contains("bad.yaml:9:10: error: controller.explicit.f_b: the explicit design fails "
                                  "J f_b + Lambda p == 0: (J f_b + Lambda p)[1] has the residual x1 - 1"));
  // A chi list that does not match g's columns.
  CHECK_THAT(error_of(base + "patrol:\n  - {robots: [1, 2], polynomials: [\"x^2 + y^2 - 1\"]}\n"
                             "controller:\n  chi: [{min: -1, max: 1, initial: 0}, {min: -1, max: 1, initial: 0}, "
                             "{min: -1, max: 1, initial: 0}]\n"),
             Catch::Contains("controller.chi has 3 entries but g has 2 columns"));
}

TEST_CASE("kinematic.limit_speed scales the points to the speed limits, off by default", "[kinematic][speed]") {
  // Example 2's unscaled field moves P faster than speed_fraction 1/2 of v_max 0.2 m/s within 3 s.
  const auto fast_out = fresh_dir("unlimited");
  REQUIRE(run(load("example2.yaml", {"timing.duration_s=3"}), engine::RunMode::Kinematic, fast_out).ok);
  const Csv fast = read_csv(fast_out / "trajectory.csv");
  const std::size_t v = fast.column("v_mps");
  double fastest = 0.0;
  for (const auto& row : fast.rows) fastest = std::max(fastest, std::stod(row.at(v)));
  CHECK(fastest > 0.3);
  const auto slow_out = fresh_dir("limited");
  const worlds::Scenario s = load("example2.yaml", {"timing.duration_s=3", "kinematic.limit_speed=true"});
  REQUIRE(run(s, engine::RunMode::Kinematic, slow_out).ok);
  const Csv slow = read_csv(slow_out / "trajectory.csv");
  REQUIRE(slow.rows.size() == fast.rows.size());
  // No P faster than 0.1 m/s; where the limit acts, the fastest robot of that time is at it (one
  // factor for all robots), and where it does not the run is the unscaled one.
  std::size_t limited_times = 0;
  for (std::size_t r = 0; r < slow.rows.size(); r += 3) {
    double fastest_now = 0.0;
    for (std::size_t i = r; i < r + 3; ++i) {
      CHECK(std::stod(slow.rows[i].at(v)) <= 0.1 * (1 + 1e-12));
      fastest_now = std::max(fastest_now, std::stod(slow.rows[i].at(v)));
    }
    if (fastest_now > 0.1 * (1 - 1e-9)) ++limited_times;
  }
  CHECK(limited_times > 5);
  CHECK(slow.rows.at(0) == fast.rows.at(0));  // at t = 0 the field is slower than the limit
  // scenario.yaml keeps the key (written only when set).
  CHECK(worlds::load_scenario_file((slow_out / "scenario.yaml").string()).kinematic.limit_speed);
  CHECK(read_text(fast_out / "scenario.yaml").find("limit_speed") == std::string::npos);
}

TEST_CASE("physics-only settings in a kinematic run give one warning naming them", "[kinematic][warnings]") {
  const auto out = fresh_dir("ignored");
  const worlds::Scenario s =
      load("example3.yaml", {"timing.duration_s=1", "noise.pose_sigma_m=0.01", "ground.wheel_friction=0.5"});
  REQUIRE(run(s, engine::RunMode::Kinematic, out).ok);
  const Csv e = read_csv(out / "events.csv");
  std::size_t warnings = 0;
  for (const auto& row : e.rows) {
    if (row.at(1) == "warning" && row.at(2).find("ignored in kinematic mode") != std::string::npos) {
      ++warnings;
      CHECK(row.at(2).find("noise.pose_sigma_m") != std::string::npos);
      CHECK(row.at(2).find("ground.wheel_friction") != std::string::npos);
      CHECK(row.at(2).starts_with("--set '"));  // located at the override that wrote it
    }
  }
  CHECK(warnings == 1);
  // Physics mode uses them: no such warning.
  CHECK(worlds::kinematic_mode_warning(load("example3.yaml")).empty());
}

TEST_CASE("controller.explicit with g alone takes f_b and Lambda from the closed form", "[kinematic][explicit]") {
  const std::string head =
      "version: 1\n"
      "robots:\n"
      "  - {x_m: 0.5, y_m: 0.2, theta_rad: 0}\n"
      "patrol:\n"
      "  - {robots: [1], polynomials: [\"x^2 + y^2 - 1\"]}\n"
      "timing: {duration_s: 2}\n";
  // The tangent of the circle: J g = 2 x1 y1 - 2 y1 x1 = 0.
  const worlds::Scenario s =
      worlds::load_scenario_text(head + "controller:\n  explicit: {g: [[\"y1\"], [\"-x1\"]]}\n", "g.yaml");
  const engine::ControllerSetup setup = engine::build_controller(s);
  CHECK(setup.design.explicit_data);
  REQUIRE(setup.design.g.cols == 1);
  const engine::ControllerSetup closed = engine::build_controller(worlds::load_scenario_text(head, "c.yaml"));
  CHECK(setup.design.f_b == closed.design.f_b);
  CHECK(setup.design.lambda(0, 0) == closed.design.lambda(0, 0));
  // scenario.yaml writes g alone and loads back to it.
  const worlds::Scenario back = worlds::load_scenario_text(worlds::emit_scenario(s), "scenario.yaml");
  REQUIRE(back.controller.explicit_design);
  CHECK(back.controller.explicit_design->f_b.empty());
  CHECK(back.controller.explicit_design->g.size() == 2);
  // A g that is not tangent is refused by the exact check, at controller.explicit.g.
  try {
    engine::build_controller(
        worlds::load_scenario_text(head + "controller:\n  explicit: {g: [[\"x1\"], [\"y1\"]]}\n", "bad.yaml"));
    FAIL("a non-tangent g was accepted");
  } catch (const worlds::ScenarioError& e) {
    REQUIRE(!e.diagnostics().empty());
    CHECK(e.diagnostics()[0].key_path == "controller.explicit.g");
    CHECK_THAT(e.diagnostics()[0].message, Catch::Contains("J g == 0"));
  }
}
