// The robustness model through a whole physics run: a scripted push is an event, moves the robot
// and is listed in the summary; calibration errors drawn from the seed are reported and change the
// motion the controller does not know about.

#include "engine_test_support.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>

using namespace hybridnav;

namespace {

nlohmann::json summary_of(const std::filesystem::path& dir) {
  return nlohmann::json::parse(test::read_text(dir / "summary.json"));
}

}  // namespace

TEST_CASE("physics run: a scripted push is logged, listed and moves the robot", "[physics][robustness]") {
  const std::vector<std::string> base = {"timing.duration_s=4", "snapshots.times_s=[]"};
  const auto calm = test::load("experiment3.yaml", base);
  auto pushed_sets = base;
  pushed_sets.push_back("disturbances=[{t_s: 1.0, robot: 2, impulse_Ns: [0.0, 0.03]}]");
  const auto pushed = test::load("experiment3.yaml", pushed_sets);
  const auto a = test::fresh_dir("calm"), b = test::fresh_dir("pushed");
  REQUIRE(test::run(calm, engine::RunMode::Physics, a).ok);
  REQUIRE(test::run(pushed, engine::RunMode::Physics, b).ok);
  CHECK_THAT(test::read_text(b / "events.csv"), Catch::Contains(",push,\"robot 2: impulse (0, 0.03) N s (scripted)\""));
  CHECK_THAT(test::read_text(a / "events.csv"), !Catch::Contains(",push,"));
  const auto j = summary_of(b);
  REQUIRE(j["robustness"]["push_count"] == 1);
  CHECK(j["robustness"]["pushes"][0]["robot"] == 2);
  CHECK(j["robustness"]["pushes"][0]["kind"] == "scripted");
  // Before the push the runs agree; after it robot 2 is somewhere else (0.03 N s on 0.27 kg: ~0.1 m/s
  // for an instant; the controller brings it back, so the largest deviation is a few millimetres).
  const auto ta = test::read_csv(a / "trajectory.csv"), tb = test::read_csv(b / "trajectory.csv");
  const std::size_t ct = ta.column("t_s"), cr = ta.column("robot"), cy = ta.column("y_m");
  double before = 0.0, after = 0.0;
  for (std::size_t r = 0; r < ta.rows.size(); ++r) {
    if (ta.rows[r][cr] != "2") continue;
    const double d = std::abs(std::stod(ta.rows[r][cy]) - std::stod(tb.rows[r][cy]));
    (std::stod(ta.rows[r][ct]) < 0.95 ? before : after) =
        std::max(std::stod(ta.rows[r][ct]) < 0.95 ? before : after, d);
  }
  CHECK(before == 0.0);
  CHECK(after > 1e-3);
}

TEST_CASE("physics run: calibration errors are drawn from the seed, reported and change the motion",
          "[physics][robustness]") {
  const std::vector<std::string> base = {"timing.duration_s=4", "snapshots.times_s=[]", "seed=5"};
  auto sets = base;
  sets.push_back("noise.wheel_radius_sigma=0.05");
  sets.push_back("noise.axle_length_sigma=0.05");
  const auto nominal = test::load("experiment3.yaml", base);
  const auto off = test::load("experiment3.yaml", sets);
  const auto a = test::fresh_dir("nominal"), b = test::fresh_dir("calibrated");
  REQUIRE(test::run(nominal, engine::RunMode::Physics, a).ok);
  REQUIRE(test::run(off, engine::RunMode::Physics, b).ok);
  const auto cal = summary_of(b)["robustness"]["calibration"];
  REQUIRE(cal.size() == 3);
  double largest = 0.0;
  for (const auto& c : cal) {
    largest = std::max({largest, std::abs(c["left_wheel_radius_error"].get<double>()),
                        std::abs(c["axle_length_error"].get<double>())});
    CHECK(c["left_wheel_radius_m"].get<double>() == Approx(0.016 * (1.0 + c["left_wheel_radius_error"].get<double>())));
  }
  CHECK(largest > 0.005);  // sigma 5 %: three robots' draws are not all tiny
  CHECK(summary_of(a)["robustness"]["calibration"][0]["left_wheel_radius_error"] == 0.0);
  CHECK(test::read_text(a / "trajectory.csv") != test::read_text(b / "trajectory.csv"));
  // The same seed draws the same errors.
  const auto c = test::fresh_dir("calibrated-again");
  REQUIRE(test::run(off, engine::RunMode::Physics, c).ok);
  CHECK(test::read_text(b / "trajectory.csv") == test::read_text(c / "trajectory.csv"));
}
