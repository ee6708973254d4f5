// The typed run summary: summary.json read back from real runs gives the summary the run
// produced (every field), writes back the same bytes, and malformed files are refused with the
// file and the key.

#include "engine/run_summary.hpp"
#include "engine_test_support.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <set>

using namespace hybridnav;
using namespace hybridnav::test;

namespace {

// Runs, then checks: the file is summary_text(the run's summary), and from_json(file) equals it.
engine::RunSummary round_trip(const std::string& file, engine::RunMode mode, const std::vector<std::string>& sets,
                              const std::string& name) {
  const auto out = fresh_dir("summary-" + name);
  const engine::RunResult r = run(load(file, sets), mode, out);
  REQUIRE(r.ok);
  const std::string text = read_text(out / "summary.json");
  CHECK(engine::summary_text(r.summary) == text);
  const engine::RunSummary back = engine::read_run_summary(out / "summary.json");
  CHECK(back == r.summary);
  CHECK(engine::to_json(back) == nlohmann::json::parse(text));
  CHECK(engine::summary_text(back) == text);
  return back;
}

std::string refusal(const nlohmann::json& j) {
  try {
    (void)engine::from_json(j, "runs/x/summary.json");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST_CASE("summary.json round-trips through RunSummary, every field equal", "[summary]") {
  SECTION("kinematic, hybrid (continuous time)") {
    const auto s = round_trip("example2.yaml", engine::RunMode::Kinematic,
                              {"timing.duration_s=20", "snapshots.times_s=[]"}, "kinematic");
    CHECK(s.mode == engine::RunMode::Kinematic);
    CHECK(s.controller == controller::ControllerType::Hybrid);
    CHECK(s.jump_count == s.jumps.size());
    CHECK_FALSE(s.physics.has_value());
    CHECK_FALSE(s.safety.has_value());
    CHECK_FALSE(s.control_ticks.has_value());
    CHECK(s.laps.size() == 3);
    REQUIRE(s.mean_speed_mps.has_value());
    CHECK(*s.mean_speed_mps > 0.0);
  }
  SECTION("kinematic, sampled ORCA (safety and sampled fields)") {
    const auto s = round_trip("example2.yaml", engine::RunMode::Kinematic,
                              {"timing.duration_s=10", "snapshots.times_s=[]", "controller.type=orca"}, "orca");
    CHECK(s.controller == controller::ControllerType::Orca);
    CHECK(s.kinematic_integrator == "sampled");
    CHECK(s.control_ticks.has_value());
    CHECK(s.safety.has_value());
  }
  SECTION("physics, barrier certificates") {
    const auto s =
        round_trip("experiment2.yaml", engine::RunMode::Physics,
                   {"timing.duration_s=3", "snapshots.times_s=[]", "controller.type=barrier_certificate"}, "physics");
    REQUIRE(s.physics.has_value());
    CHECK(s.physics->min_body_distance_m.has_value());
    CHECK(s.physics->min_body_distance.has_value());
    CHECK(s.physics->physics_substeps > 0);
    CHECK(s.safety.has_value());
    CHECK(s.control_ticks.has_value());
  }
}

TEST_CASE("mean_speed_mps is the mean over robots of path length over time", "[summary]") {
  // Points on straight lines at the control period: the sampled loop moves P by u T per tick, so the
  // mean speed is the time average of |u| over the robots, which trajectory.csv samples every tick.
  const auto out = fresh_dir("summary-speed");
  const auto s = load("example2.yaml", {"timing.duration_s=5", "snapshots.times_s=[]", "kinematic.integrator=sampled",
                                        "timing.output_period_s=0.033"});
  const engine::RunResult r = run(s, engine::RunMode::Kinematic, out);
  REQUIRE(r.ok);
  const Csv traj = read_csv(out / "trajectory.csv");
  const std::size_t v = traj.column("v_mps"), t = traj.column("t_s");
  double sum = 0.0;
  std::size_t n = 0;
  const double end = std::stod(traj.rows.back()[t]);
  for (const auto& row : traj.rows) {
    if (std::stod(row[t]) >= end - 1e-9) continue;  // the last sample has no period after it
    sum += std::stod(row[v]);
    ++n;
  }
  REQUIRE(r.summary.mean_speed_mps.has_value());
  CHECK(*r.summary.mean_speed_mps == Approx(sum / static_cast<double>(n)).epsilon(1e-6));
}

TEST_CASE("from_json refuses what is not a run summary, naming the file and the key", "[summary]") {
  const auto out = fresh_dir("summary-refusals");
  REQUIRE(
      run(load("example2.yaml", {"timing.duration_s=1", "snapshots.times_s=[]"}), engine::RunMode::Kinematic, out).ok);
  const nlohmann::json good = nlohmann::json::parse(read_text(out / "summary.json"));
  CHECK(refusal(good) == "(accepted)");

  nlohmann::json j = good;
  j["status"] = "done";
  CHECK(refusal(j) == "runs/x/summary.json: status: \"done\" is not a run status (\"ok\" or \"failed\")");
  j = good;
  j.erase("status");
  CHECK(refusal(j) == "runs/x/summary.json: status: missing (not a run summary?)");
  // A campaign's run.json is not a summary.
  CHECK(refusal({{"plan_hash", "f51eaf4f8630c997"}, {"index", 0}, {"seed", 1}}) ==
        "runs/x/summary.json: status: missing (not a run summary?)");
  CHECK(refusal(nlohmann::json::array()) == "runs/x/summary.json: is not a JSON object (array)");
  j = good;
  j["colisions"] = 0;
  CHECK(refusal(j) == "runs/x/summary.json: colisions: unknown key (not a field of a run summary)");
  j = good;
  j["jump_count"] = -1;
  CHECK(refusal(j) == "runs/x/summary.json: jump_count: must be a non-negative integer");
  j = good;
  j["mode"] = "hybrid";
  CHECK_THAT(refusal(j), Catch::Contains("mode: \"hybrid\" is not a mode"));
  j = good;
  j["status"] = "failed";
  CHECK(refusal(j) == "runs/x/summary.json: error: missing: a failed run says why");
  j = good;
  j["contacts_robot_robot"] = 0;  // one physics field alone
  CHECK_THAT(refusal(j), Catch::StartsWith("runs/x/summary.json: contacts_robot_obstacle, max_penetration_m") &&
                             Catch::Contains("physics fields come together"));
  j = good;
  j["obstacle_clearance"] = {{{"obstacle", "w"}, {"kind", "area"}, {"min", 1.0}, {"robot", 1}, {"t_s", 0.0}}};
  CHECK(refusal(j) ==
        "runs/x/summary.json: obstacle_clearance[0].kind: \"area\" is not a clearance kind (\"distance_m\" or "
        "\"factor_value\")");

  // Null values are std::nullopt.
  j = good;
  j["time_to_converge_s"] = nullptr;
  j["converged"] = false;
  CHECK_FALSE(engine::from_json(j, "x").time_to_converge_s.has_value());

  // A file that is not JSON, or absent.
  { std::ofstream(out / "bad.json") << "{ half"; }
  CHECK_THROWS_WITH(engine::read_run_summary(out / "bad.json"), Catch::Contains("bad.json is not valid JSON"));
  CHECK_THROWS_WITH(engine::read_run_summary(out / "none.json"),
                    Catch::Contains("cannot read") && Catch::Contains("none.json"));
}

TEST_CASE("docs/outputs.md's summary.json key tables are the summary's field tables", "[summary][schema]") {
  const std::string doc = read_text(std::string(HYBRIDNAV_SOURCE_DIR) + "/docs/outputs.md");
  REQUIRE(!doc.empty());
  const auto tables = engine::summary_key_docs();
  // The top level, jumps, min_pair_margin, obstacle_clearance, the physics group and its three
  // objects with robustness's three lists, the safety group.
  CHECK(tables.size() == 11);
  std::set<std::string> keys;
  for (const auto& t : tables) {
    CAPTURE(t.heading);
    // On a mismatch the expected table is printed: paste it into the doc (`hybridnav validate
    // --summary-keys` prints them all), or fix the field table.
    CHECK(doc_table(doc, t.heading) == t.markdown);
  }
  // Every key a real summary holds is in a table: physics with barrier certificates and a push.
  const auto out = fresh_dir("summary-doc-keys");
  const auto r = run(
      load("experiment2.yaml", {"timing.duration_s=0.5", "snapshots.times_s=[]", "controller.type=barrier_certificate",
                                "noise.push_rate_per_s=50", "noise.push_impulse_Ns=0.0001"}),
      engine::RunMode::Physics, out);
  REQUIRE(r.ok);
  std::string all;
  for (const auto& t : tables) all += t.markdown;
  const auto walk = [&](const auto& self, const nlohmann::json& j) -> void {
    if (j.is_array()) {
      for (const auto& e : j) self(self, e);
    } else if (j.is_object()) {
      for (auto it = j.begin(); it != j.end(); ++it) {
        CAPTURE(it.key());
        CHECK(all.find("| `" + it.key() + "` |") != std::string::npos);
        self(self, it.value());
      }
    }
  };
  walk(walk, nlohmann::json::parse(read_text(out / "summary.json")));
}

TEST_CASE("the summary's field tables refuse wrong types and nested keys with the key path", "[summary]") {
  const auto out = fresh_dir("summary-refusals-physics");
  REQUIRE(run(load("experiment2.yaml", {"timing.duration_s=0.3", "snapshots.times_s=[]", "noise.push_rate_per_s=50",
                                        "noise.push_impulse_Ns=0.0001"}),
              engine::RunMode::Physics, out)
              .ok);
  const nlohmann::json good = nlohmann::json::parse(read_text(out / "summary.json"));
  CHECK(refusal(good) == "(accepted)");
  REQUIRE(!good["robustness"]["slip"].empty());

  nlohmann::json j = good;
  j["robustness"]["slip"][0]["samples"] = 1.5;
  CHECK(refusal(j) == "runs/x/summary.json: robustness.slip[0].samples: must be a non-negative integer");
  j = good;
  j["robustness"]["calibration"][0]["axle_m"] = 0.1;
  CHECK(refusal(j) ==
        "runs/x/summary.json: robustness.calibration[0].axle_m: unknown key (not a field of a run summary)");
  j = good;
  j["robustness"].erase("contact_model");
  CHECK(refusal(j) == "runs/x/summary.json: robustness.contact_model: missing (not a run summary?)");
  j = good;
  j["robustness"]["contact_model"] = "ice";
  CHECK(refusal(j) ==
        "runs/x/summary.json: robustness.contact_model: \"ice\" is not a contact model (\"creep\" or \"coulomb\")");
  j = good;
  j["robustness"]["push_count"] = 1000;
  CHECK(refusal(j) == "runs/x/summary.json: robustness.push_count: does not match the pushes listed");
  j = good;
  j["sim_time_s"] = "120";
  CHECK(refusal(j) == "runs/x/summary.json: sim_time_s: must be a number, not string");
  j = good;
  j["scenario"] = nullptr;
  CHECK(refusal(j) == "runs/x/summary.json: scenario: is null");
  j = good;
  j["laps"] = {1.0, true};
  CHECK(refusal(j) == "runs/x/summary.json: laps[1]: must be a number, not boolean");
  j = good;
  j["controller"] = "pid";
  CHECK_THAT(refusal(j),
             Catch::Contains("controller: \"pid\" is not a controller (\"hybrid\", \"barrier_certificate\""));
  j = good;
  j.erase("min_body_distance_m");
  CHECK_THAT(refusal(j),
             Catch::StartsWith("runs/x/summary.json: min_body_distance_m: missing although contacts_robot_robot"));
  // The safety group alone.
  j = good;
  j["safety_failed_ticks"] = 0;
  CHECK_THAT(refusal(j),
             Catch::Contains("safety_infeasible_ticks, safety_fallback_ticks, active_constraints_mean: missing") &&
                 Catch::Contains("safety filter fields come together"));
}
