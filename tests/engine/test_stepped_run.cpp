// The stepped-run shape of both modes (engine/stepped_run.hpp): the observers see every tick and
// every trajectory row, the same rows trajectory.csv has; the sense step's estimator is what the
// controller reads; the tick clock counts as the loops do.

#include "engine/run_observer.hpp"
#include "engine/sense_stage.hpp"
#include "engine/simulation.hpp"
#include "engine/tick_clock.hpp"
#include "engine_test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace hybridnav;
using namespace hybridnav::test;

namespace {

// Records what an observer sees.
struct Recorder final : engine::RunObserver {
  std::vector<std::uint64_t> ticks;
  std::vector<double> sample_t;
  std::vector<std::vector<double>> sample_xy;
  int last_ticks{0}, last_samples{0};
  void on_tick(const engine::RunTick& t) override {
    ticks.push_back(t.tick);
    last_ticks += t.last ? 1 : 0;
  }
  void on_sample(const engine::RunSample& s) override {
    sample_t.push_back(s.t_s);
    sample_xy.emplace_back(s.positions.begin(), s.positions.end());
    last_samples += s.last ? 1 : 0;
  }
};

// Moves every observed position by a fixed offset.
struct ShiftingEstimator final : engine::PoseEstimator {
  double dx{0.0};
  std::uint64_t calls{0};
  void estimate(const engine::SenseInput& in, std::span<double> positions, std::span<double>) override {
    CHECK(in.tick == calls);
    ++calls;
    for (std::size_t i = 0; i < positions.size(); i += 2) positions[i] += dx;
  }
};

}  // namespace

TEST_CASE("tick clock: whole ticks over the duration, rows at the output period and the snapshots", "[stepped]") {
  const worlds::Scenario s = load("example1.yaml", {"timing.duration_s=400", "timing.control_period_s=0.033",
                                                    "timing.output_period_s=0.33", "snapshots.times_s=[1.0]"});
  const engine::TickClock clock(s);
  CHECK(clock.tick_count() == 12122);  // 400 / 0.033 = 12121.2...
  CHECK(clock.output_every() == 10);
  CHECK(clock.tick_at(0.33) == 10);  // 0.33 / 0.033 is 9.999... in doubles
  CHECK(clock.is_output_tick(0));
  CHECK(clock.is_output_tick(20));
  CHECK_FALSE(clock.is_output_tick(21));
  CHECK(clock.is_output_tick(30));  // floor(1.0 / 0.033) = 30 and the next
  CHECK(clock.is_output_tick(31));
  CHECK(clock.is_output_tick(12122));
}

TEST_CASE("stepped run: the observers see every tick and the rows of trajectory.csv, in both modes", "[stepped]") {
  for (const auto mode : {engine::RunMode::Physics, engine::RunMode::Kinematic}) {
    CAPTURE(static_cast<int>(mode));
    worlds::Scenario s =
        load("example1.yaml", {"timing.duration_s=3", "snapshots.times_s=[1.05]", "kinematic.integrator=sampled"});
    const engine::ControllerSetup setup = engine::build_controller(s);
    Recorder rec;
    engine::NumericTable trajectory;
    engine::RunSettings settings;
    settings.trajectory = &trajectory;
    settings.observers.push_back(&rec);
    const engine::RunResult r = engine::run_scenario(s, setup, mode, settings);
    REQUIRE(r.ok);
    const engine::TickClock clock(s);
    REQUIRE(rec.ticks.size() == clock.tick_count() + 1);
    for (std::size_t k = 0; k < rec.ticks.size(); ++k) CHECK(rec.ticks[k] == k);
    CHECK(rec.last_ticks == 1);
    CHECK(rec.last_samples == 1);
    const std::size_t n = s.robots.size();
    const std::size_t cols = trajectory.columns.size();
    REQUIRE(rec.sample_t.size() * n == trajectory.rows());
    for (std::size_t k = 0; k < rec.sample_t.size(); ++k) {
      for (std::size_t i = 0; i < n; ++i) {
        const double* row = &trajectory.values[(k * n + i) * cols];
        CHECK(row[0] == rec.sample_t[k]);
        CHECK(row[2] == rec.sample_xy[k][2 * i]);
        CHECK(row[3] == rec.sample_xy[k][2 * i + 1]);
      }
    }
  }
}

TEST_CASE("stepped run: the continuous kinematic loop shows its samples", "[stepped]") {
  const worlds::Scenario s = load("example1.yaml", {"timing.duration_s=3", "kinematic.integrator=adaptive"});
  const engine::ControllerSetup setup = engine::build_controller(s);
  Recorder rec;
  engine::NumericTable trajectory;
  engine::RunSettings settings;
  settings.trajectory = &trajectory;
  settings.observers.push_back(&rec);
  REQUIRE(engine::run_scenario(s, setup, engine::RunMode::Kinematic, settings).ok);
  CHECK(rec.ticks.empty());
  CHECK(rec.sample_t.size() * s.robots.size() == trajectory.rows());
  CHECK(rec.last_samples == 1);
}

TEST_CASE("stepped run: the sense step's estimator is what the controller reads", "[stepped]") {
  for (const auto mode : {engine::RunMode::Physics, engine::RunMode::Kinematic}) {
    CAPTURE(static_cast<int>(mode));
    const worlds::Scenario s = load("example1.yaml", {"timing.duration_s=2"});
    engine::RunSession plain(s, engine::build_controller(s), mode);
    engine::RunSession shifted(s, engine::build_controller(s), mode);
    ShiftingEstimator zero, shift;
    shift.dx = 0.05;
    plain.stepped_run().sense_stage().set_estimator(&zero);
    shifted.stepped_run().sense_stage().set_estimator(&shift);
    for (int k = 0; k < 5; ++k) {
      for (auto* sim : {&plain, &shifted}) {
        const auto w = sim->controller_wheel_speeds();
        sim->step(std::vector<controller::WheelSpeeds>(w.begin(), w.end()));
      }
    }
    plain.sense();
    shifted.sense();
    const auto a = plain.stepped_run().observed_positions();
    const auto b = shifted.stepped_run().observed_positions();
    const auto ta = plain.stepped_run().true_positions();
    CHECK(zero.calls == 6);
    CHECK(shift.calls == 6);
    if (mode == engine::RunMode::Kinematic) CHECK(std::equal(a.begin(), a.end(), ta.begin()));  // exact sensing
    // The shifted controller saw other poses, so it drove elsewhere.
    CHECK(b[0] != a[0]);
    CHECK(shifted.stepped_run().true_positions()[0] != ta[0]);
  }
}
