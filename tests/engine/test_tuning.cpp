// controller.tuning: auto on scenarios written from docs/scenarios.md with only robots, targets
// and obstacles (scenarios/tuning/): the defaults do not converge, auto converges and keeps the
// robots moving; the stall and empty-Xi hints never suggest a setting that is already set.

#include "engine/controller_events.hpp"
#include "engine_test_support.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <random>

using namespace hybridnav;
using namespace hybridnav::test;

namespace {

nlohmann::json summary(const std::filesystem::path& dir) {
  return nlohmann::json::parse(read_text(dir / "summary.json"));
}

// The speed of every robot in the last trajectory row (m/s).
std::vector<double> final_speeds(const std::filesystem::path& dir) {
  const Csv t = read_csv(dir / "trajectory.csv");
  std::map<int, double> v;
  for (const auto& row : t.rows) v[std::stoi(row[1])] = std::abs(std::stod(row[5]));
  std::vector<double> out;
  for (const auto& [robot, speed] : v) out.push_back(speed);
  return out;
}

}  // namespace

TEST_CASE("tuning: auto converges and patrols where the manual defaults fail", "[tuning][kinematic]") {
  // These files write no tuning key, so they run under tuning: auto by default now; the manual
  // defaults are asked for explicitly.
  for (const char* name : {"circle5", "quartic3", "leader3"}) {
    INFO(name);
    const std::string file = std::string("../tuning/") + name + ".yaml";
    const auto out_d = fresh_dir(std::string("tuning-default-") + name);
    REQUIRE(
        run(load(file, {"snapshots.times_s=[]", "controller.tuning=manual"}), engine::RunMode::Kinematic, out_d).ok);
    CHECK(summary(out_d)["converged"] == false);
    // Written without tuning keys, the file gets tuning: auto.
    CHECK(load(file, {}).controller.tuning == worlds::Tuning::Auto);
    CHECK(load(file, {}).controller.tuning_defaulted);
    const auto out_a = fresh_dir(std::string("tuning-auto-") + name);
    REQUIRE(run(load(file, {"snapshots.times_s=[]", "controller.tuning=auto"}), engine::RunMode::Kinematic, out_a).ok);
    const nlohmann::json j = summary(out_a);
    CHECK(j["converged"] == true);
    CHECK(j["collisions"] == 0);
    // Every robot on a curve keeps going round it (laps about the origin, where the curves are).
    const auto& lpm = j["laps_per_minute"];
    for (std::size_t i = 0; i < lpm.size(); ++i) CHECK(std::abs(lpm[i].get<double>()) > 0.3);
  }
}

TEST_CASE("tuning: auto on two circles and on the 5-robot circle in physics", "[tuning][physics]") {
  const auto out = fresh_dir("tuning-two-circles");
  REQUIRE(run(load("../tuning/two_circles6.yaml",
                   {"snapshots.times_s=[]", "controller.tuning=auto", "timing.duration_s=60"}),
              engine::RunMode::Kinematic, out)
              .ok);
  const nlohmann::json j = summary(out);
  CHECK(j["converged"] == true);
  CHECK(j["collisions"] == 0);
  for (double v : final_speeds(out)) CHECK(v > 0.02);  // still patrolling at the end
  const auto out_p = fresh_dir("tuning-circle5-physics");
  REQUIRE(run(load("../tuning/circle5.yaml", {"snapshots.times_s=[]", "controller.tuning=auto"}),
              engine::RunMode::Physics, out_p)
              .ok);
  const nlohmann::json jp = summary(out_p);
  CHECK(jp["converged"] == true);
  CHECK(jp["collisions"] == 0);
  CHECK(jp["contacts_robot_robot"] == 0);
  for (std::size_t i = 0; i < 5; ++i) CHECK(std::abs(jp["laps_per_minute"][i].get<double>()) > 0.3);
}

TEST_CASE("the stall and empty-Xi hints never suggest a setting that is already set", "[tuning][diagnostics]") {
  const worlds::Scenario plain = load("example2.yaml");
  const engine::ControllerSetup a = engine::build_controller(plain);
  const std::vector<double> k = a.model->initial_k();
  controller::FieldEvaluation e;
  e.V = 0.3;
  std::string m = engine::hybrid_stall_message(*a.model, e, k, 0.0);
  CHECK_THAT(m, Catch::Contains("controller.chi_mode: unit_speed"));
  CHECK_THAT(m, Catch::Contains("controller.barrier: local"));
  CHECK_THAT(m, Catch::Contains("controller.tuning: auto"));
  CHECK_THAT(engine::xi_empty_hint(*a.model), Catch::Contains("controller.tuning: auto"));
  const engine::ControllerSetup b =
      engine::build_controller(load("example2.yaml", {"controller.chi_mode=unit_speed", "controller.barrier=local"}));
  m = engine::hybrid_stall_message(*b.model, e, k, 0.0);
  CHECK_THAT(m, !Catch::Contains("chi_mode"));
  CHECK_THAT(m, !Catch::Contains("controller.barrier"));
  CHECK_THAT(engine::xi_empty_hint(*b.model), !Catch::Contains("controller.barrier"));
  const engine::ControllerSetup c = engine::build_controller(load("example2.yaml", {"controller.tuning=auto"}));
  m = engine::hybrid_stall_message(*c.model, e, c.model->initial_k(), 0.0);
  CHECK_THAT(m, !Catch::Contains("tuning"));
  CHECK_THAT(m, !Catch::Contains("chi_mode"));
  CHECK_THAT(engine::xi_empty_hint(*c.model), !Catch::Contains("tuning"));
}

TEST_CASE("tuning: auto arrives, then patrols: the ring between two discs and 10 robots from a grid",
          "[tuning][kinematic]") {
  // Both fail with the defaults (ring8: V = 1.16 and 17 barrier crossings; circle10 with the
  // product barrier: V = 1.8e-3 after 120 s). With auto (chi_mode arrive_then_patrol) the robot
  // still arriving falls behind the one already on the curve instead of riding beside it.
  struct Case {
    const char* file;
    std::vector<std::string> manual;
  };
  for (const Case& c : {Case{"../tuning/ring8.yaml", {"controller.tuning=manual"}},
                        Case{"../scaling/circle10.yaml", {"controller.tuning=manual", "controller.barrier=product"}}}) {
    INFO(c.file);
    std::vector<std::string> base = {"snapshots.times_s=[]", "kinematic.integrator=sampled"};
    std::vector<std::string> manual = base;
    manual.insert(manual.end(), c.manual.begin(), c.manual.end());
    const auto out_d = fresh_dir("tuning-arrive-default");
    REQUIRE(run(load(c.file, manual), engine::RunMode::Kinematic, out_d).ok);
    CHECK(summary(out_d)["converged"] == false);
    std::vector<std::string> tuned = base;
    tuned.push_back("controller.tuning=auto");
    const auto out_a = fresh_dir("tuning-arrive-auto");
    REQUIRE(run(load(c.file, tuned), engine::RunMode::Kinematic, out_a).ok);
    const nlohmann::json j = summary(out_a);
    CHECK(j["converged"] == true);
    CHECK(j["collisions"] == 0);
    const auto& lpm = j["laps_per_minute"];
    for (std::size_t i = 0; i < lpm.size(); ++i) CHECK(std::abs(lpm[i].get<double>()) > 0.3);
  }
}

TEST_CASE("the scaling gallery's circles, 20 to 100 robots from a jittered grid, converge and patrol with tuning: auto",
          "[tuning][kinematic][scaling]") {
  // docs/scaling.md: before b per group with the patrol yield (and d0 at the contact distance)
  // these ended at V = 1.2e-4, 16 and 670 with robots queued off the circle.
  for (const char* name : {"circle20", "circle50", "circle100"}) {
    INFO(name);
    const auto out = fresh_dir(std::string("scaling-") + name);
    REQUIRE(run(load(std::string("../scaling/") + name + ".yaml", {"snapshots.times_s=[]"}), engine::RunMode::Kinematic,
                out)
                .ok);
    const nlohmann::json j = summary(out);
    CHECK(j["converged"] == true);
    CHECK(j["collisions"] == 0);
    CHECK(j["min_pair_distance_m"].get<double>() > 0.25);
    for (double v : final_speeds(out)) CHECK(v > 0.09);  // everyone at the patrol speed (0.1 m/s) at the end
  }
}

TEST_CASE("controller.local_barrier.scope: group with tuning: manual, team with tuning: auto", "[tuning][scope]") {
  const worlds::Scenario manual =
      load("../scaling/circle10.yaml", {"controller.tuning=manual", "controller.local_barrier.scope=group"});
  CHECK(engine::build_controller(manual).model->grouped_barrier);
  CHECK_FALSE(
      engine::build_controller(load("../scaling/circle10.yaml", {"controller.tuning=manual"})).model->grouped_barrier);
  const engine::ControllerSetup team =
      engine::build_controller(load("../scaling/circle10.yaml", {"controller.local_barrier.scope=team"}));
  CHECK_FALSE(team.model->grouped_barrier);
  REQUIRE(team.tuning);
  for (const auto& reason : team.tuning->reasons) CHECK_THAT(reason, !Catch::StartsWith("barrier: b per robot group"));
  CHECK(engine::build_controller(load("../scaling/circle10.yaml", {"controller.local_barrier.scope=group"}))
            .model->grouped_barrier);
  CHECK_THROWS_WITH(load("../scaling/circle10.yaml", {"controller.local_barrier.scope=each"}),
                    Catch::Contains("controller.local_barrier.scope"));
}

TEST_CASE("the product barrier on swap50: b(x0) = 10^992 is named, not overflowed, and the run ends",
          "[tuning][diagnostics]") {
  // Its first empty Xi (at 7.26 s) used to abort the run: the hint wrote b_min = exp(2284) (10^992).
  const worlds::Scenario s = load("../scaling/swap50.yaml",
                                  {"snapshots.times_s=[]", "controller.barrier=product", "controller.tuning=manual"});
  const engine::ControllerSetup setup = engine::build_controller(s);
  REQUIRE(setup.model->log_b_min > 700.0);
  const std::string hint = engine::xi_empty_hint(*setup.model);
  CHECK_THAT(hint, Catch::Contains("a smaller controller.b_min than e^2284."));
  const auto out = fresh_dir("swap50-product");
  const auto result = run(s, engine::RunMode::Kinematic, out);
  CHECK(result.ok);
  const nlohmann::json j = summary(out);
  CHECK(j["status"] == "ok");
  CHECK(j["sim_time_s"].get<double>() > 89.9);
  CHECK_THAT(read_text(out / "events.csv"), Catch::Contains("a smaller controller.b_min than e^"));
}

TEST_CASE("the slide: formation10 bends around the discs and patrols; l is unchanged and b does not decrease along it",
          "[tuning][kinematic][slide]") {
  // Before the slide (and the gamma1 cap of the sampled loop) the formation either chattered in
  // place (0.01 laps/min) or stopped with robot 6 at the south disc.
  const auto out = fresh_dir("formation10-slide");
  REQUIRE(run(load("../scaling/formation10.yaml", {"snapshots.times_s=[]"}), engine::RunMode::Kinematic, out).ok);
  const nlohmann::json j = summary(out);
  CHECK(j["converged"] == true);
  CHECK(j["collisions"] == 0);
  CHECK(j["min_obstacle_clearance_m"].get<double>() > 0.05);
  for (const auto& lpm : j["laps_per_minute"]) CHECK(std::abs(lpm.get<double>()) > 0.5);

  const engine::ControllerSetup setup = engine::build_controller(load("../scaling/formation10.yaml"));
  const controller::NavigationModel& with = *setup.model;
  REQUIRE(with.local_slide > 0.0);
  controller::NavigationModel without = with;
  without.local_slide = 0.0;
  controller::FieldWorkspace ws_with(with), ws_without(without);
  const std::vector<double> k = with.initial_k();
  std::size_t sliding = 0;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> jitter(-0.6, 0.6);
  std::vector<double> factors(with.factor_count());
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> x = setup.problem.initial_state;
    for (double& c : x) c += jitter(rng);
    controller::barrier_factors(with, x, factors);
    if (*std::min_element(factors.begin(), factors.end()) <= 0.0) continue;  // collision-free states only
    const controller::FieldEvaluation e1 = controller::evaluate_field(with, x, k, ws_with);
    const controller::FieldEvaluation e0 = controller::evaluate_field(without, x, k, ws_without);
    CHECK(controller::scaled_l(e1, k) * std::exp(e1.l_log_scale) ==
          Approx(controller::scaled_l(e0, k) * std::exp(e0.l_log_scale)).epsilon(1e-12));
    std::vector<double> f1(with.n), f0(with.n);
    controller::field_velocity(e1, ws_with, f1);
    controller::field_velocity(e0, ws_without, f0);
    double dlogb = 0.0, moved = 0.0;
    for (std::size_t q = 0; q < with.n; ++q) {
      dlogb += ws_with.grad_log_b[q] * (f1[q] - f0[q]);
      moved += std::abs(f1[q] - f0[q]);
    }
    CHECK(dlogb >= -1e-12 * moved);
    sliding += moved > 0.0 ? 1 : 0;
  }
  CHECK(sliding > 5);
}
