// Issue 23, "the method where it loses", on the scaling gallery's files under their defaults
// (tuning: auto): the 4-robot antipodal swap converges within 1.5x the barrier certificates' time
// (velocity_scaling rate_bounded), and on the two rings the inner ring, whose neighbours are inside
// each other's reach, patrols at the speed limit instead of yielding for good (the yield release).

#include "engine_test_support.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <map>

using namespace hybridnav;
using namespace hybridnav::test;

namespace {

nlohmann::json summary_of(const std::filesystem::path& dir) {
  return nlohmann::json::parse(read_text(dir / "summary.json"));
}

}  // namespace

TEST_CASE("swap4 under the defaults converges within 1.5x the barrier certificates' time, without collision",
          "[swaps][kinematic]") {
  const auto out_h = fresh_dir("swap4-hybrid");
  REQUIRE(run(load("../scaling/swap4.yaml", {"snapshots.times_s=[]", "timing.duration_s=45"}),
              engine::RunMode::Kinematic, out_h)
              .ok);
  const auto out_bc = fresh_dir("swap4-bc");
  REQUIRE(run(load("../scaling/swap4.yaml",
                   {"snapshots.times_s=[]", "timing.duration_s=45", "controller.type=barrier_certificate",
                    "controller.barrier_certificate.safety_radius_m=0.2"}),
              engine::RunMode::Kinematic, out_bc)
              .ok);
  const nlohmann::json h = summary_of(out_h), bc = summary_of(out_bc);
  REQUIRE(bc["converged"] == true);
  CHECK(h["converged"] == true);
  CHECK(h["collisions"] == 0);
  CHECK(h["min_pair_distance_m"].get<double>() > 0.2);
  INFO("hybrid " << h["time_to_converge_s"] << " s, barrier certificates " << bc["time_to_converge_s"] << " s");
  CHECK(h["time_to_converge_s"].get<double>() <= 1.5 * bc["time_to_converge_s"].get<double>());
}

TEST_CASE("two rings: the inner ring patrols at >= 80 % of the speed limit once on its curve", "[rings][kinematic]") {
  // Without the yield release the inner ring settles at 0.027 m/s for good (docs/scaling.md); with it,
  // once every inner robot is within 6 mm of its curve (at about 35 s), at 0.0995 m/s.
  const auto out = fresh_dir("two-rings");
  REQUIRE(run(load("../scaling/two_rings30.yaml", {"snapshots.times_s=[]", "timing.duration_s=50"}),
              engine::RunMode::Kinematic, out)
              .ok);
  CHECK(summary_of(out)["collisions"] == 0);
  // Mean speed of each inner-ring robot (1-12) over the last 8 s.
  const Csv t = read_csv(out / "trajectory.csv");
  const std::size_t ct = t.column("t_s"), cr = t.column("robot"), cv = t.column("v_mps");
  std::map<int, std::pair<double, int>> speed;
  for (const auto& row : t.rows) {
    const int robot = std::stoi(row[cr]);
    if (robot > 12 || std::stod(row[ct]) < 42.0) continue;
    speed[robot].first += std::abs(std::stod(row[cv]));
    speed[robot].second += 1;
  }
  REQUIRE(speed.size() == 12);
  for (const auto& [robot, s] : speed) {
    INFO("robot " << robot);
    CHECK(s.first / s.second >= 0.8 * 0.1);  // the patrol speed limit: speed_fraction 1/2 x 0.2 m/s
  }
}
