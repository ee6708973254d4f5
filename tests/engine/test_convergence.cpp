// Convergence (docs/outputs.md): a run has converged when it completed and V stayed below
// metrics.convergence_v_tolerance at every observation from time_to_converge_s to the end, for at
// least convergence_hold_s (5 % of timing.duration_s). A dip below the tolerance in the last
// ticks is not convergence, and a failed run never converged.

#include "engine_test_support.hpp"
#include "engine/run_metrics.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <functional>

using namespace hybridnav;
using namespace hybridnav::test;

namespace {

// Example 1's four target points (its polynomials p are x - x_target, y - y_target per robot).
constexpr std::array<double, 8> kTargets{-1.0, -0.5, 1.0, 0.5, -1.0, 0.5, 1.0, -0.5};

// The targets with robot 1 moved off by `offset_m` along x: V = offset^2.
std::array<double, 8> off_target(double offset_m) {
  std::array<double, 8> x = kTargets;
  x[0] += offset_m;
  return x;
}

// Feeds the metrics an observation every 0.5 s over [0, end_s], V below the tolerance (1e-4)
// where below(t) holds (V = 1e-6) and above it elsewhere (V = 1e-2).
void observe_schedule(engine::RunMetrics& metrics, double end_s, const std::function<bool(double)>& below) {
  std::vector<engine::RunEvent> events;
  for (int k = 0; 0.5 * k <= end_s; ++k) {
    const double t = 0.5 * k;
    const auto x = off_target(below(t) ? 1e-3 : 0.1);
    metrics.observe(t, x, events);
  }
}

struct Example1 {
  worlds::Scenario scenario = load("example1.yaml", {"timing.duration_s=100", "snapshots.times_s=[]"});
  engine::ControllerSetup setup = engine::build_controller(scenario);
};

}  // namespace

TEST_CASE("convergence needs V below the tolerance for the hold time up to the end", "[convergence]") {
  const Example1 ex;
  REQUIRE(ex.scenario.metrics.convergence_v_tolerance == 1e-4);
  CHECK(engine::convergence_hold_s(ex.scenario) == Approx(5.0));  // 5 % of 100 s
  {
    // The schedule's two levels are where they should be.
    engine::RunMetrics m(ex.scenario, *ex.setup.model);
    std::vector<engine::RunEvent> events;
    m.observe(0.0, off_target(1e-3), events);
    CHECK(m.last_V() == Approx(1e-6));
    m.observe(0.5, off_target(0.1), events);
    CHECK(m.last_V() == Approx(1e-2));
  }
  struct Case {
    const char* what;
    std::function<bool(double)> below;
    bool converged;
    double since_s;
  };
  const Case cases[] = {
      {"below from 50 s on", [](double t) { return t >= 50.0; }, true, 50.0},
      {"below for the last 5.5 s", [](double t) { return t >= 94.5; }, true, 94.5},
      {"below for exactly the hold time", [](double t) { return t >= 95.0; }, true, 95.0},
      {"below only for the last 4.5 s", [](double t) { return t >= 95.5; }, false, 0.0},
      {"below only at the last observation", [](double t) { return t >= 100.0; }, false, 0.0},
      {"below from the start", [](double) { return true; }, true, 0.0},
      {"below early, above again from 90 s", [](double t) { return t < 90.0; }, false, 0.0},
      {"two stretches: the last one counts", [](double t) { return (t >= 20.0 && t < 40.0) || t >= 70.0; }, true, 70.0},
      {"never below", [](double) { return false; }, false, 0.0},
  };
  for (const Case& c : cases) {
    CAPTURE(c.what);
    engine::RunMetrics m(ex.scenario, *ex.setup.model);
    observe_schedule(m, 100.0, c.below);
    CHECK(m.converged() == c.converged);
    engine::RunSummary s;
    m.write_summary(s, 100.0, true);
    CHECK(s.converged == c.converged);
    REQUIRE(s.convergence_hold_s.has_value());
    CHECK(*s.convergence_hold_s == Approx(5.0));
    CHECK(s.convergence_v_tolerance == 1e-4);
    if (c.converged) {
      REQUIRE(s.time_to_converge_s.has_value());
      CHECK(*s.time_to_converge_s == c.since_s);
      CHECK(m.time_to_converge_s() == c.since_s);
    } else {
      CHECK_FALSE(s.time_to_converge_s.has_value());
      CHECK(m.time_to_converge_s() < 0.0);
    }
  }
}

TEST_CASE("a failed run never converged, whatever V did", "[convergence]") {
  const Example1 ex;
  engine::RunMetrics m(ex.scenario, *ex.setup.model);
  observe_schedule(m, 60.0, [](double t) { return t >= 10.0; });
  REQUIRE(m.converged());  // V has been below the tolerance for 50 s of the run so far

  const std::string error = "the run took longer than its wall-time limit";
  engine::RunSummary failed;
  engine::finish_run_summary(failed, ex.scenario, ex.setup, engine::RunMode::Kinematic, m, error, 60.0, 1.0, "x.yaml");
  CHECK(failed.status == engine::RunStatus::Failed);
  CHECK_FALSE(failed.converged);
  CHECK_FALSE(failed.time_to_converge_s.has_value());
  const nlohmann::json j = engine::to_json(failed);
  CHECK(j["converged"] == false);
  CHECK(j["time_to_converge_s"].is_null());
  std::vector<engine::RunEvent> events;
  engine::finish_run_events(events, ex.scenario, m, error, 60.0);
  bool failed_event = false;
  for (const auto& e : events) {
    CHECK(e.kind != "converged");
    failed_event = failed_event || e.kind == "failed";
  }
  CHECK(failed_event);

  // The same metrics in a run that completed: converged since 10 s, with its event.
  engine::RunSummary ok;
  engine::finish_run_summary(ok, ex.scenario, ex.setup, engine::RunMode::Kinematic, m, "", 60.0, 1.0, "x.yaml");
  CHECK(ok.converged);
  CHECK(ok.time_to_converge_s == 10.0);
  std::vector<engine::RunEvent> ok_events;
  engine::finish_run_events(ok_events, ex.scenario, m, "", 60.0);
  REQUIRE_FALSE(ok_events.empty());
  CHECK(ok_events.back().kind == "converged");
  CHECK(ok_events.back().t_s == 10.0);
}

TEST_CASE("a run whose V dips below the tolerance only in its last seconds has not converged",
          "[convergence][kinematic]") {
  // Example 3 (kinematic) brings V below 1e-4 at t_c = 335.9 s and keeps it there: over 400 s it
  // has converged. The same run cut off 9 s after t_c (the trajectory is the same up to there)
  // ends with V below the tolerance but held for less than 5 % of its duration: not converged.
  const auto summary_of = [](double duration_s, const std::string& tag) {
    const auto out = fresh_dir("convergence-" + tag);
    const engine::RunResult r = run(load("example3.yaml", {"timing.duration_s=" + std::to_string(duration_s),
                                                           "snapshots.times_s=[]"}),
                                    engine::RunMode::Kinematic, out);
    INFO(r.error);
    REQUIRE(r.ok);
    const nlohmann::json j = nlohmann::json::parse(read_text(out / "summary.json"));
    CHECK(j["convergence_hold_s"].get<double>() == Approx(0.05 * duration_s));
    return j;
  };
  const nlohmann::json full = summary_of(400.0, "full");
  REQUIRE(full["converged"] == true);
  const double t_c = full["time_to_converge_s"].get<double>();
  CHECK(t_c > 300.0);
  CHECK(t_c < 380.0);

  // Cut so that V is below the tolerance for about half the hold time at the end.
  const double short_end = std::ceil(t_c / (1.0 - 0.5 * engine::kConvergenceHoldFraction));
  const nlohmann::json cut = summary_of(short_end, "cut");
  CHECK(cut["status"] == "ok");
  CHECK(cut["final_V"].get<double>() < 1e-4);
  CHECK(cut["converged"] == false);
  CHECK(cut["time_to_converge_s"].is_null());

  // Cut so that the stretch below the tolerance is longer than the hold: converged from t_c.
  const double long_end = std::ceil(t_c / (1.0 - engine::kConvergenceHoldFraction)) + 1.0;
  const nlohmann::json held = summary_of(long_end, "held");
  CHECK(held["converged"] == true);
  CHECK(held["time_to_converge_s"].get<double>() == t_c);
}
