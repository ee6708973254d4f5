// timeseries.csv: one row per trajectory sample time, whose window minima give exactly the
// summary's minima, in physics, continuous kinematic and sampled (baseline) runs.

#include "engine/run_summary.hpp"

#include "engine_test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>

using namespace hybridnav;
using namespace hybridnav::test;

namespace {

double column_min(const Csv& csv, const std::string& name) {
  const std::size_t c = csv.column(name);
  double m = std::numeric_limits<double>::infinity();
  for (const auto& row : csv.rows) m = std::min(m, std::stod(row[c]));
  return m;
}

// The rows match trajectory.csv's times, the minima match summary.json, V ends at final_V.
void check_against_summary(const std::filesystem::path& dir, std::size_t robots) {
  const Csv series = read_csv(dir / "timeseries.csv");
  const Csv traj = read_csv(dir / "trajectory.csv");
  const engine::RunSummary summary = engine::read_run_summary(dir / "summary.json");
  REQUIRE(summary.ok());
  REQUIRE(series.rows.size() * robots == traj.rows.size());
  const std::size_t ts = series.column("t_s"), tt = traj.column("t_s");
  for (std::size_t k = 0; k < series.rows.size(); ++k) CHECK(series.rows[k][ts] == traj.rows[k * robots][tt]);
  REQUIRE(summary.min_pair_distance_m.has_value());
  CHECK(column_min(series, "min_pair_distance_m") == *summary.min_pair_distance_m);
  if (summary.min_obstacle_clearance_m) {
    CHECK(column_min(series, "min_obstacle_clearance_m") == *summary.min_obstacle_clearance_m);
  }
  REQUIRE(summary.final_V.has_value());
  CHECK(std::stod(series.rows.back()[series.column("V")]) == Approx(*summary.final_V).epsilon(1e-9));
  // Which pair: robot numbers a-b with a < b.
  for (const auto& row : series.rows) {
    const std::string& pair = row[series.column("min_pair")];
    const auto dash = pair.find('-');
    REQUIRE(dash != std::string::npos);
    CHECK(std::stoul(pair.substr(0, dash)) < std::stoul(pair.substr(dash + 1)));
    CHECK(std::stoul(pair.substr(dash + 1)) <= robots);
  }
}

}  // namespace

TEST_CASE("time series: physics rows, minima equal to the summary's, saturation and slip", "[timeseries]") {
  const auto dir = fresh_dir("timeseries-physics");
  const auto s = load("experiment2.yaml", {"timing.duration_s=6", "noise.pose_sigma_m=0.003"});
  REQUIRE(run(s, engine::RunMode::Physics, dir).ok);
  check_against_summary(dir, s.robots.size());
  const Csv series = read_csv(dir / "timeseries.csv");
  for (const char* c : {"log10_b", "gamma1", "gamma2", "chi_1", "jump_margin", "saturation_fraction", "slip_mean_mps",
                        "slip_max_mps"}) {
    CAPTURE(c);
    CHECK_NOTHROW(series.column(c));
  }
  for (const auto& row : series.rows) {
    const double sat = std::stod(row[series.column("saturation_fraction")]);
    CHECK((sat >= 0.0 && sat <= 1.0));
    CHECK(std::stod(row[series.column("slip_max_mps")]) >= std::stod(row[series.column("slip_mean_mps")]));
    CHECK(std::stod(row[series.column("gamma1")]) > 0.0);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("time series: continuous kinematic and sampled baseline runs", "[timeseries]") {
  {
    const auto dir = fresh_dir("timeseries-kinematic");
    const auto s = load("experiment3.yaml", {"timing.duration_s=8"});
    REQUIRE(run(s, engine::RunMode::Kinematic, dir).ok);
    check_against_summary(dir, s.robots.size());
    const Csv series = read_csv(dir / "timeseries.csv");
    CHECK_THROWS(series.column("saturation_fraction"));  // no wheels in kinematic runs
    // k changes only at jumps: the gains in the rows take as many distinct values as jumps allow.
    std::set<std::string> gammas;
    for (const auto& row : series.rows) gammas.insert(row[series.column("gamma1")]);
    const engine::RunSummary summary = engine::read_run_summary(dir / "summary.json");
    CHECK(gammas.size() <= summary.jump_count + 1);
    std::filesystem::remove_all(dir);
  }
  {
    const auto dir = fresh_dir("timeseries-orca");
    const auto s = load("experiment3.yaml", {"timing.duration_s=4", "controller.type=orca"});
    REQUIRE(run(s, engine::RunMode::Kinematic, dir).ok);
    check_against_summary(dir, s.robots.size());
    const Csv series = read_csv(dir / "timeseries.csv");
    CHECK_THROWS(series.column("gamma1"));
    const std::set<std::string> statuses = {"solved", "fallback", "infeasible", "failed"};
    for (const auto& row : series.rows) {
      CHECK(statuses.count(row[series.column("safety_status")]) == 1);
      CHECK(std::stoul(row[series.column("active_constraints")]) <= s.robots.size());
    }
    std::filesystem::remove_all(dir);
  }
}
