// The physics mode: the paper's Examples 1-3 and Experiments 1-3 in Bullet with and without pose
// noise, determinism, independent noise streams, bad input before any stepping.

#include "common/random_streams.hpp"
#include "engine/physics_run.hpp"
#include "engine/simulation.hpp"
#include "engine_test_support.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>

using namespace hybridnav;
using namespace hybridnav::test;

namespace {

struct PhysicsOutcome {
  nlohmann::json summary;
  Csv trajectory;
};

PhysicsOutcome run_physics(const std::string& file, const std::vector<std::string>& sets, const std::string& tag) {
  const auto out = fresh_dir("physics-" + tag);
  const worlds::Scenario s = load(file, sets);
  const engine::RunResult r = run(s, engine::RunMode::Physics, out);
  INFO(r.error);
  REQUIRE(r.ok);
  return {nlohmann::json::parse(read_text(out / "summary.json")), read_csv(out / "trajectory.csv")};
}

// The physical checks every paper run must pass: no contact of any kind, nothing outside.
void check_clean(const nlohmann::json& j) {
  CHECK(j["status"] == "ok");
  CHECK(j["contacts_robot_robot"] == 0);
  CHECK(j["contacts_robot_obstacle"] == 0);
  CHECK(j["outside_arena_steps"] == 0);
  CHECK(j["min_body_distance_m"].get<double>() > 0.0);
}

const char* kNoise[] = {"noise.pose_sigma_m=0", "noise.pose_sigma_m=0.005"};

}  // namespace

// Documented tolerances (docs/paper-reproduction.md): targets within 5 cm (Examples 1), V below
// 1e-3 and a quarter lap along the curve (Examples 2), followers at 0.5 +- 0.05 m and the leader
// within 5 cm of its circle (Examples 3).

void check_targets_reached(const char* file) {
  const double targets[4][2] = {{-1, -0.5}, {1, 0.5}, {-1, 0.5}, {1, -0.5}};
  for (const char* noise : kNoise) {
    CAPTURE(file, noise);
    // Both converge after about 1000 s (V < 1e-4 at 1045 s and 976 s without noise).
    const PhysicsOutcome o = run_physics(file, {noise, "timing.duration_s=1200"}, std::string("1-") + file);
    check_clean(o.summary);
    const auto pos = final_positions(o.trajectory);
    for (int i = 0; i < 4; ++i) {
      CHECK(std::hypot(pos.at(i + 1).first - targets[i][0], pos.at(i + 1).second - targets[i][1]) < 0.05);
    }
  }
}

// The two long runs are separate test cases so that ctest can run them in parallel.
TEST_CASE("physics: Example 1 reaches its targets", "[physics][paper]") { check_targets_reached("example1.yaml"); }
TEST_CASE("physics: Experiment 1 reaches its targets", "[physics][paper]") {
  check_targets_reached("experiment1.yaml");
}

TEST_CASE("physics: Example 2 and Experiment 2 reach the curve and move along it", "[physics][paper]") {
  for (const char* file : {"example2.yaml", "experiment2.yaml"}) {
    for (const char* noise : kNoise) {
      CAPTURE(file, noise);
      const PhysicsOutcome o = run_physics(file, {noise}, std::string("2-") + file);
      check_clean(o.summary);
      CHECK(o.summary["final_V"].get<double>() < 1e-3);
      for (std::size_t i = 0; i < 3; ++i) CHECK(std::abs(o.summary["laps"][i].get<double>()) > 0.2);
    }
  }
}

TEST_CASE("physics: Example 3 and Experiment 3 keep the followers at 0.5", "[physics][paper]") {
  for (const char* file : {"example3.yaml", "experiment3.yaml"}) {
    for (const char* noise : kNoise) {
      CAPTURE(file, noise);
      const PhysicsOutcome o = run_physics(file, {noise}, std::string("3-") + file);
      check_clean(o.summary);
      CHECK(o.summary["collisions"] == 0);
      const auto pos = final_positions(o.trajectory);
      const auto [x1, y1] = pos.at(1);
      CHECK(std::hypot(x1, y1) == Approx(std::sqrt(1.0 / 8.0)).margin(0.05));
      for (int f : {2, 3}) CHECK(std::hypot(pos.at(f).first - x1, pos.at(f).second - y1) == Approx(0.5).margin(0.05));
      CHECK(std::abs(o.summary["laps"][0].get<double>()) > 1.0);
    }
  }
}

TEST_CASE("physics: the same scenario and seed give byte-identical outputs", "[physics][determinism]") {
  const std::vector<std::string> sets = {
      "timing.duration_s=15",        "noise.pose_sigma_m=0.005",         "noise.heading_sigma_rad=0.02",
      "noise.wheel_gain_sigma=0.05", "noise.wheel_bias_sigma_radps=0.2", "noise.delay_ticks=2",
      "ground.wheel_friction=0.4"};
  std::vector<std::filesystem::path> dirs;
  for (int i = 0; i < 2; ++i) {
    dirs.push_back(fresh_dir("determinism-" + std::to_string(i)));
    REQUIRE(run(load("experiment2.yaml", sets), engine::RunMode::Physics, dirs.back()).ok);
  }
  for (const char* f : {"trajectory.csv", "timeseries.csv", "events.csv", "scenario.yaml"}) {
    CAPTURE(f);
    CHECK(read_text(dirs[0] / f) == read_text(dirs[1] / f));
  }
  // summary.json too, but for its two wall-clock fields.
  auto strip = [](nlohmann::json j) {
    j.erase("wall_time_s");
    j.erase("real_time_factor");
    return j.dump();
  };
  CHECK(strip(nlohmann::json::parse(read_text(dirs[0] / "summary.json"))) ==
        strip(nlohmann::json::parse(read_text(dirs[1] / "summary.json"))));
  // Another seed gives another run.
  auto other_sets = sets;
  other_sets.push_back("seed=2");
  const auto other = fresh_dir("determinism-seed2");
  REQUIRE(run(load("experiment2.yaml", other_sets), engine::RunMode::Physics, other).ok);
  CHECK(read_text(other / "trajectory.csv") != read_text(dirs[0] / "trajectory.csv"));
}

TEST_CASE("physics: noise streams are independent per robot and per source", "[physics][noise]") {
  CHECK(common::stream_seed(1, "pose/1") != common::stream_seed(1, "pose/2"));
  CHECK(common::stream_seed(1, "pose/1") != common::stream_seed(1, "heading/1"));
  CHECK(common::stream_seed(1, "pose/1") != common::stream_seed(2, "pose/1"));
  // Draws are N(0, 1).
  common::GaussianStream g(common::stream_seed(7, "test"));
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double v = g.normal();
    sum += v;
    sum2 += v * v;
  }
  CHECK(sum / n == Approx(0.0).margin(0.01));
  CHECK(sum2 / n == Approx(1.0).epsilon(0.01));
  // Turning other noise sources on does not change the position measurements' stream: the first
  // tick's measured positions are the same.
  const std::vector<std::string> base = {"timing.duration_s=1", "noise.pose_sigma_m=0.01"};
  auto with = base;
  with.insert(with.end(), {"noise.heading_sigma_rad=0.05", "noise.wheel_gain_sigma=0.1"});
  const PhysicsOutcome a = run_physics("experiment2.yaml", base, "noise-a");
  const PhysicsOutcome b = run_physics("experiment2.yaml", with, "noise-b");
  const std::size_t mx = a.trajectory.column("measured_x_m"), my = a.trajectory.column("measured_y_m");
  const std::size_t mth = a.trajectory.column("measured_theta_rad"), tx = a.trajectory.column("x_m");
  for (std::size_t row = 0; row < 3; ++row) {  // t = 0, robots 1..3
    CHECK(a.trajectory.rows[row][mx] == b.trajectory.rows[row][mx]);
    CHECK(a.trajectory.rows[row][my] == b.trajectory.rows[row][my]);
    CHECK(a.trajectory.rows[row][mx] != a.trajectory.rows[row][tx]);    // noise is there
    CHECK(a.trajectory.rows[row][mth] != b.trajectory.rows[row][mth]);  // heading noise only in b
  }
}

TEST_CASE("physics: bad input fails cleanly before any stepping", "[physics][errors]") {
  auto load_error = [](const std::vector<std::string>& sets) -> std::string {
    try {
      load("experiment2.yaml", sets);
    } catch (const worlds::ScenarioError& e) {
      return e.what();
    }
    return "";
  };
  // The scenario loader makes the physics world's placement checks, located at the robots.
  // P points 0.305 m apart (no barrier collision) but bodies overlapping: robot 1 faces west,
  // robot 2 east, so their axles are 0.105 m apart.
  CHECK_THAT(load_error({"robots[1].x_m=0", "robots[1].y_m=0", "robots[1].theta_rad=pi", "robots[2].x_m=0.305",
                         "robots[2].y_m=0", "robots[2].theta_rad=0"}),
             Catch::Contains("robot 1 and robot 2: their chassis around the wheel axles") &&
                 Catch::Contains("error: robots[2]: "));
  // A robot outside the arena: the third (P at (0.5, 0.5)), numbered from 1. The robots get
  // names that hold no number, so that a message numbering from 0 ("robot 2 ('robot 3')" with
  // the default names) cannot pass for the right one.
  const std::vector<std::string> named = {"robots[1].name=alice", "robots[2].name=bob", "robots[3].name=carol"};
  std::vector<std::string> narrow = named;
  narrow.push_back("arena.x_max_m=0.45");
  const auto names_only_robot_3 = [](const std::string& message) {
    INFO(message);
    CHECK_THAT(message, Catch::Contains("robot 3 ('carol')") && Catch::Contains("not inside the arena [-1.6, 0.45]"));
    CHECK_THAT(message, !Catch::Contains("robot 1") && !Catch::Contains("robot 2") && !Catch::Contains("alice") &&
                            !Catch::Contains("bob"));
  };
  names_only_robot_3(load_error(narrow));
  // The physics world checks again (a scenario changed after loading): a run of such a world
  // fails before its first step and says why.
  worlds::Scenario s = load("experiment2.yaml", named);
  s.arena.x_max_m = 0.45;
  std::string world_error;
  try {
    robots::validate_config(engine::physics_config(s));
  } catch (const std::invalid_argument& e) {
    world_error = e.what();
  }
  names_only_robot_3(world_error);
  const auto out = fresh_dir("physics-bad");
  const engine::RunResult r = run(s, engine::RunMode::Physics, out);
  CHECK_FALSE(r.ok);
  names_only_robot_3(r.error);
  CHECK(r.summary.sim_time_s == 0.0);
  // Non-positive masses and radii, and a physics step that does not divide the control period,
  // are refused by the scenario loader with their location.
  CHECK_THROWS_WITH(load("experiment2.yaml", {"robot_defaults.body.chassis_mass_kg=0"}),
                    Catch::Contains("chassis_mass_kg: must be positive"));
  CHECK_THROWS_WITH(load("experiment2.yaml", {"robot_defaults.body.wheel_radius_m=-0.01"}),
                    Catch::Contains("wheel_radius_m: must be positive"));
  CHECK_THROWS_WITH(load("experiment2.yaml", {"timing.physics_dt_s=0.002"}),
                    Catch::Contains("does not divide control_period_s"));
}

TEST_CASE("physics: each wheel is clipped once, after the wheel noise, and every clip is counted",
          "[physics][noise][saturation]") {
  // Every robot commands both wheels at 12 rad/s, just under the 12.5 rad/s limit. Without wheel
  // noise nothing is clipped; with a gain noise of 0.1 the noisy command exceeds the limit when
  // f > 12.5 / 12 (z > 0.417: 34 % of the wheel commands), and those clips are counted, per tick
  // in saturated() and over the run in saturation_fraction and wheel_over_limit_steps.
  for (const double gain_sigma : {0.0, 0.1}) {
    CAPTURE(gain_sigma);
    const worlds::Scenario s = load("experiment2.yaml", {"timing.duration_s=10", "snapshots.times_s=[]",
                                                         "noise.wheel_gain_sigma=" + std::to_string(gain_sigma)});
    const double limit = s.robots[0].body.wheel_speed_max_radps;
    REQUIRE(limit == 12.5);
    const engine::ControllerSetup setup = engine::build_controller(s);
    std::vector<engine::RunEvent> events;
    engine::RunMetrics metrics(s, *setup.model);
    engine::PhysicsRunStepper sim(s, setup, events, metrics);
    const std::vector<controller::WheelSpeeds> wheels(sim.robot_count(), controller::WheelSpeeds{12.0, 12.0});
    std::uint64_t clipped = 0, commands = 0, ticks_over = 0;
    while (!sim.finished()) {
      sim.step(wheels);
      bool over = false;
      for (std::size_t i = 0; i < sim.robot_count(); ++i) {
        const robots::WheelSpeedCommand& applied = sim.run().world().robot(i).last_command();
        // What the motor got is within the limit, and clipped exactly where it says so.
        REQUIRE(std::abs(applied.left_radps) <= limit);
        REQUIRE(std::abs(applied.right_radps) <= limit);
        CHECK(applied.left_clipped == (applied.left_radps == limit));
        CHECK(applied.right_clipped == (applied.right_radps == limit));
        CHECK((sim.run().saturated()[i] != 0) == applied.clipped());
        clipped += (applied.left_clipped ? 1 : 0) + (applied.right_clipped ? 1 : 0);
        commands += 2;
        over = over || applied.clipped();
      }
      ticks_over += over ? 1 : 0;
    }
    engine::RunSummary summary;
    sim.run().write_summary(summary);
    REQUIRE(summary.physics.has_value());
    CHECK(summary.physics->wheel_over_limit_steps == ticks_over);
    CHECK(summary.physics->saturation_fraction == Approx(static_cast<double>(clipped) / static_cast<double>(commands)));
    if (gain_sigma == 0.0) {
      CHECK(clipped == 0);
    } else {
      // 303 ticks x 6 wheels: 34 % +- 4 points (over 6 binomial standard deviations).
      CHECK(static_cast<double>(clipped) / static_cast<double>(commands) == Approx(0.338).margin(0.04));
    }
  }
}
