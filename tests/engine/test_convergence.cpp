// Convergence (docs/outputs.md): a run has converged when it completed and every robot's
// first-order distance to its target set stayed at most timing.convergence_tolerance_m at every
// observation from time_to_converge_s to the end, for at least convergence_hold_s (5 % of
// timing.duration_s). A dip below the tolerance in the last ticks is not convergence, a failed run
// never converged, and the verdict does not depend on the constant a polynomial is written with.

#include "engine/run_metrics.hpp"
#include "engine/run_metrics_distance.hpp"
#include "engine_test_support.hpp"
#include "worlds/scenario_loader.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <functional>

using namespace hybridnav;
using namespace hybridnav::test;

namespace {

// Example 1's four target points (its polynomials p are x - x_target, y - y_target per robot).
constexpr std::array<double, 8> kTargets{-1.0, -0.5, 1.0, 0.5, -1.0, 0.5, 1.0, -0.5};

// The targets with robot 1 moved off by `offset_m` along x: V = offset^2, target distance offset.
std::array<double, 8> off_target(double offset_m) {
  std::array<double, 8> x = kTargets;
  x[0] += offset_m;
  return x;
}

// Feeds the metrics an observation every 0.5 s over [0, end_s], robot 1 within the tolerance
// (5 mm) where below(t) holds (1 mm off) and outside it elsewhere (0.1 m off).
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

TEST_CASE("convergence needs every target distance within the tolerance for the hold time up to the end",
          "[convergence]") {
  const Example1 ex;
  REQUIRE(ex.scenario.timing.convergence_tolerance_m == 0.005);
  CHECK(engine::convergence_hold_s(ex.scenario) == Approx(5.0));  // 5 % of 100 s
  {
    // The schedule's two levels are where they should be.
    engine::RunMetrics m(ex.scenario, *ex.setup.model);
    std::vector<engine::RunEvent> events;
    m.observe(0.0, off_target(1e-3), events);
    CHECK(m.last_V() == Approx(1e-6));
    CHECK(m.last_target_distance_m() == Approx(1e-3));
    CHECK(m.target_distances_m()[0] == Approx(1e-3));
    CHECK(m.target_distances_m()[1] == Approx(0.0).margin(1e-15));
    m.observe(0.5, off_target(0.1), events);
    CHECK(m.last_V() == Approx(1e-2));
    CHECK(m.last_target_distance_m() == Approx(0.1));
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
    CHECK(s.convergence_tolerance_m == 0.005);
    CHECK_FALSE(s.convergence_v_tolerance.has_value());
    REQUIRE(s.final_target_distance_m.has_value());
    CHECK(*s.final_target_distance_m == Approx(c.below(100.0) ? 1e-3 : 0.1));
    CHECK(s.target_distance_m.size() == 4);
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
  REQUIRE(m.converged());  // within the tolerance for 50 s of the run so far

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

TEST_CASE("a run whose target distance dips below the tolerance only in its last seconds has not converged",
          "[convergence][kinematic]") {
  // Example 3 (kinematic) brings its leader within 2 cm of its curve at t_c of about 250 s and keeps
  // it there (it is still 1 cm off at 400 s: V = 5.5e-5 there, under the old V tolerance 1e-4, but
  // not within the default 5 mm). With the tolerance at 2 cm it has converged over 400 s; the same
  // run cut off shortly after t_c (the trajectory is the same up to there) ends within the
  // tolerance but held for less than 5 % of its duration: not converged.
  const auto summary_of = [](double duration_s, const std::string& tag) {
    const auto out = fresh_dir("convergence-" + tag);
    const engine::RunResult r =
        run(load("example3.yaml", {"timing.duration_s=" + std::to_string(duration_s),
                                   "timing.convergence_tolerance_m=0.02", "snapshots.times_s=[]"}),
            engine::RunMode::Kinematic, out);
    INFO(r.error);
    REQUIRE(r.ok);
    const nlohmann::json j = nlohmann::json::parse(read_text(out / "summary.json"));
    CHECK(j["convergence_hold_s"].get<double>() == Approx(0.05 * duration_s));
    CHECK(j["convergence_tolerance_m"].get<double>() == 0.02);
    return j;
  };
  const nlohmann::json full = summary_of(400.0, "full");
  REQUIRE(full["converged"] == true);
  CHECK(full["final_target_distance_m"].get<double>() > 0.005);  // the default tolerance: not converged
  const double t_c = full["time_to_converge_s"].get<double>();
  CHECK(t_c > 200.0);
  CHECK(t_c < 320.0);

  // Cut so that the distance is within the tolerance for about half the hold time at the end.
  const double short_end = std::ceil(t_c / (1.0 - 0.5 * engine::kConvergenceHoldFraction));
  const nlohmann::json cut = summary_of(short_end, "cut");
  CHECK(cut["status"] == "ok");
  CHECK(cut["final_target_distance_m"].get<double>() < 0.02);
  CHECK(cut["converged"] == false);
  CHECK(cut["time_to_converge_s"].is_null());

  // Cut so that the stretch within the tolerance is longer than the hold: converged from t_c.
  const double long_end = std::ceil(t_c / (1.0 - engine::kConvergenceHoldFraction)) + 1.0;
  const nlohmann::json held = summary_of(long_end, "held");
  CHECK(held["converged"] == true);
  CHECK(held["time_to_converge_s"].get<double>() == t_c);
}

namespace {

// Four robots patrolling the ellipse x^2 / 1.2^2 + y^2 / 0.7^2 = 1, its polynomial as given.
std::string ellipse_scenario(const std::string& polynomial) {
  return R"(version: 1
name: ellipse_spelling
arena: {x_min_m: -1.6, x_max_m: 1.6, y_min_m: -1.0, y_max_m: 1.0}
robot_defaults: {collision_radius_m: 0.1, lookahead_m: 0.05}
robots:
  - {x_m: 0.9, y_m: 0.0, theta_rad: 0}
  - {x_m: -0.9, y_m: 0.1, theta_rad: pi}
  - {x_m: 0.0, y_m: 0.5, theta_rad: 0}
  - {x_m: 0.1, y_m: -0.4, theta_rad: pi}
patrol:
  - robots: [1, 2, 3, 4]
    polynomials: [")" +
         polynomial + R"("]
controller: {type: hybrid, tuning: auto}
timing: {duration_s: 30}
snapshots: {times_s: []}
)";
}

// The first time from which V stays below v_tol to the end of timeseries.csv (-1: never).
double v_settles_s(const std::filesystem::path& dir, double v_tol) {
  const Csv ts = read_csv(dir / "timeseries.csv");
  const std::size_t t_col = ts.column("t_s"), v_col = ts.column("V");
  double since = -1.0;
  for (const auto& row : ts.rows) {
    if (std::stod(row[v_col]) < v_tol) {
      if (since < 0) since = std::stod(row[t_col]);
    } else {
      since = -1.0;
    }
  }
  return since;
}

}  // namespace

TEST_CASE("two spellings of one ellipse give the same verdict at the same time", "[convergence][kinematic]") {
  // 70.56 (x^2/1.44 + y^2/0.49 - 1) = 49 x^2 + 144 y^2 - 70.56: the same curve, V 70.56^2 apart.
  nlohmann::json summaries[2];
  std::filesystem::path dirs[2];
  const char* spellings[2] = {"x^2/1.44 + y^2/0.49 - 1", "49*x^2 + 144*y^2 - 70.56"};
  for (int k = 0; k < 2; ++k) {
    const worlds::Scenario s = worlds::load_scenario_text(ellipse_scenario(spellings[k]), "ellipse.yaml");
    dirs[k] = fresh_dir(std::string("convergence-ellipse-") + char('a' + k));
    const engine::RunResult r = run(s, engine::RunMode::Kinematic, dirs[k]);
    INFO(r.error);
    REQUIRE(r.ok);
    summaries[k] = nlohmann::json::parse(read_text(dirs[k] / "summary.json"));
  }
  REQUIRE(summaries[0]["converged"] == true);
  CHECK(summaries[1]["converged"] == true);
  CHECK(summaries[1]["time_to_converge_s"].get<double>() ==
        Approx(summaries[0]["time_to_converge_s"].get<double>()).margin(0.034));  // one control tick
  // V tells them apart by the constant: a tolerance on V would settle them at different times.
  CHECK(summaries[1]["final_V"].get<double>() > 1000.0 * summaries[0]["final_V"].get<double>());
  const double v_a = v_settles_s(dirs[0], 1e-4), v_b = v_settles_s(dirs[1], 1e-4);
  CHECK(v_a >= 0.0);
  CHECK(v_b > v_a + 0.5);
}

TEST_CASE("multiplying every target polynomial by a constant changes no target distance", "[convergence]") {
  // Example 3's leader curve and formation distances, scaled by c; the distances at random states
  // equal the unscaled ones to rounding, and so does every verdict fed the same observations.
  const worlds::Scenario base = load("example3.yaml", {"snapshots.times_s=[]", "timing.duration_s=100"});
  const engine::ControllerSetup setup = engine::build_controller(base);
  const controller::NavigationModel& m = *setup.model;
  const std::size_t n = m.n_agents;
  std::uint64_t state = 12345;
  const auto uniform = [&state]() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  for (double c : {1e-3, 0.5, 7.0, 1e4}) {
    CAPTURE(c);
    std::vector<controller::Polynomial> scaled;
    for (const auto& poly : setup.problem.targets)
      scaled.push_back(poly * controller::Polynomial(controller::from_double(c)));
    const controller::CompiledPolynomials p_scaled(scaled, 2 * n);
    engine::TargetDistance plain(m.p, n), other(p_scaled, n);
    std::vector<double> x(2 * n), d_plain(n), d_scaled(n);
    for (int trial = 0; trial < 50; ++trial) {
      for (double& v : x) v = 3.0 * uniform() - 1.5;
      const double a = plain.measure(x, d_plain), b = other.measure(x, d_scaled);
      CHECK(b == Approx(a).epsilon(1e-12));
      for (std::size_t i = 0; i < n; ++i) CHECK(d_scaled[i] == Approx(d_plain[i]).epsilon(1e-12));
    }
  }
}

TEST_CASE("target distance: a circle's radial error, a formation's distance error, 0 for a free robot",
          "[convergence]") {
  // Robot 1 on the circle x^2 + y^2 - 1 (times 3), robot 2 tied to robot 1 at distance 0.5
  // (times 10), robot 3 free.
  using controller::Polynomial;
  const auto v = [](std::uint32_t i) { return Polynomial::variable(i); };
  const Polynomial circle = (v(0) * v(0) + v(1) * v(1) - Polynomial(1)) * Polynomial(3);
  const Polynomial dx = v(0) - v(2), dy = v(1) - v(3);
  const Polynomial formation = (dx * dx + dy * dy - Polynomial(controller::Rational(1, 4))) * Polynomial(10);
  const std::vector<Polynomial> rows{circle, formation};
  const controller::CompiledPolynomials p(rows, 6);
  engine::TargetDistance td(p, 3);
  std::vector<double> d(3);
  // Robot 1 at radius 1.01 (1 cm out), robot 2 0.503 from it (3 mm long), robot 3 anywhere.
  const std::vector<double> x{1.01, 0.0, 1.01, 0.503, 5.0, 5.0};
  const double largest = td.measure(x, d);
  CHECK(td.row_distances()[0] == Approx(0.01).epsilon(0.01));   // (r^2 - 1) / (2 r) = 0.00995
  CHECK(td.row_distances()[1] == Approx(0.003).epsilon(0.01));  // (D^2 - d^2) / (2 D)
  CHECK(d[0] == td.row_distances()[0]);                         // robot 1: both rows, the larger
  CHECK(d[1] == td.row_distances()[1]);
  CHECK(d[2] == 0.0);
  CHECK(largest == d[0]);
  CHECK(td.farthest_robot() == 0);
  // At the circle's centre the gradient vanishes: "far", finite.
  const std::vector<double> centre{0.0, 0.0, 0.0, 0.5, 0.0, 0.0};
  td.measure(centre, d);
  CHECK(d[0] == engine::kUndefinedTargetDistanceM);
}
