// The estimation layer in physics runs (scenario section `estimation`): `none` changes nothing;
// under noise and calibration errors the controller reads a better pose than the measurement and
// the calibration finds each robot's wheels; wheels given from outside (Python, the Robotarium
// facade) are corrected as well, within the wheel limit; kinematic mode warns that it ignores it.

#include "engine/simulation.hpp"
#include "engine_test_support.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>

using namespace hybridnav;

namespace {

const std::vector<std::string> kShort = {"timing.duration_s=6", "snapshots.times_s=[]", "seed=5"};

std::vector<std::string> with(std::vector<std::string> sets, const std::vector<std::string>& more) {
  sets.insert(sets.end(), more.begin(), more.end());
  return sets;
}

double column_mean(const test::Csv& t, const std::string& name, double from_s) {
  const std::size_t c = t.column(name), ct = t.column("t_s");
  double sum = 0.0;
  int n = 0;
  for (const auto& r : t.rows) {
    if (std::stod(r[ct]) < from_s) continue;
    sum += std::stod(r[c]);
    ++n;
  }
  return n ? sum / n : 0.0;
}

}  // namespace

TEST_CASE("estimation none leaves a physics run byte-identical", "[physics][estimation]") {
  const auto plain =
      test::load("experiment3.yaml", with(kShort, {"noise.pose_sigma_m=0.01", "noise.wheel_radius_sigma=0.05"}));
  const auto none = test::load("experiment3.yaml",
                               with(kShort, {"noise.pose_sigma_m=0.01", "noise.wheel_radius_sigma=0.05",
                                             "estimation.pose_filter=none", "estimation.wheel_calibration=none"}));
  const auto a = test::fresh_dir("est-plain"), b = test::fresh_dir("est-none");
  REQUIRE(test::run(plain, engine::RunMode::Physics, a).ok);
  REQUIRE(test::run(none, engine::RunMode::Physics, b).ok);
  for (const char* f : {"trajectory.csv", "events.csv", "timeseries.csv", "scenario.yaml"}) {
    CAPTURE(f);
    CHECK(test::read_text(a / f) == test::read_text(b / f));
  }
  CHECK_THAT(test::read_text(a / "scenario.yaml"), !Catch::Contains("estimation"));
}

TEST_CASE("estimation in physics: the filter beats the measurement, the calibration finds the wheels",
          "[physics][estimation]") {
  const auto s = test::load("experiment3.yaml",
                            {"timing.duration_s=60", "snapshots.times_s=[]", "seed=5", "noise.pose_sigma_m=0.01",
                             "noise.wheel_radius_sigma=0.05", "noise.axle_length_sigma=0.05",
                             "estimation.pose_filter=kalman", "estimation.wheel_calibration=online"});
  const auto dir = test::fresh_dir("est-on");
  REQUIRE(test::run(s, engine::RunMode::Physics, dir).ok);
  const test::Csv t = test::read_csv(dir / "timeseries.csv");
  // docs/estimation.md: the largest robot's error, 1.2-1.5 mm against 14-18 mm measured.
  const double filtered = column_mean(t, "filter_error_max_m", 10.0);
  const double measured = column_mean(t, "measurement_error_max_m", 10.0);
  INFO("filtered " << filtered << " m, measured " << measured << " m");
  CHECK(measured > 0.012);
  CHECK(filtered < measured / 5.0);
  // The radii within 0.5 % of the drawn ones after 30 s (the axle converges to the physics'
  // effective one, about 1 % shorter than the body's: docs/estimation.md).
  const auto j = nlohmann::json::parse(test::read_text(dir / "summary.json"));
  const auto& cal = j["robustness"]["calibration"];
  REQUIRE(cal.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string r = std::to_string(i + 1);
    const double left = cal[i]["left_wheel_radius_m"], right = cal[i]["right_wheel_radius_m"];
    const double axle = cal[i]["axle_length_m"];
    CAPTURE(r, left, right, axle);
    for (const auto& row : t.rows) {
      if (std::stod(row[t.column("t_s")]) < 30.0) continue;
      CHECK(std::abs(std::stod(row[t.column("wheel_radius_left_m_" + r)]) / left - 1.0) < 0.005);
      CHECK(std::abs(std::stod(row[t.column("wheel_radius_right_m_" + r)]) / right - 1.0) < 0.005);
      CHECK(std::abs(std::stod(row[t.column("axle_length_m_" + r)]) / axle - 1.0) < 0.02);
    }
  }
}

TEST_CASE("estimation in physics: the calibration finds the creep contact's side slip, m / (2 C)",
          "[physics][estimation]") {
  // Experiment 2 patrols its curve (unit-speed chi): the side slip of every robot's axle is
  // v_lat = -(m / 2C) v w under the default creep (docs/estimation.md).
  const auto s =
      test::load("experiment2.yaml", {"timing.duration_s=40", "snapshots.times_s=[]", "seed=5",
                                      "controller.chi_mode=unit_speed", "noise.wheel_radius_sigma=0.05",
                                      "noise.axle_length_sigma=0.05", "estimation.wheel_calibration=online"});
  const auto dir = test::fresh_dir("est-slip");
  REQUIRE(test::run(s, engine::RunMode::Physics, dir).ok);
  const test::Csv t = test::read_csv(dir / "timeseries.csv");
  const auto& body = s.robots[0].body;
  const double expected = (body.chassis_mass_kg + 2.0 * body.wheel_mass_kg) / (2.0 * s.ground.slip_stiffness_N_per_mps);
  for (const auto& row : t.rows) {
    if (std::stod(row[t.column("t_s")]) < 20.0) continue;
    for (const char* r : {"1", "2", "3"}) {
      CAPTURE(r, row[t.column("t_s")]);
      CHECK(std::stod(row[t.column(std::string("lateral_slip_s_") + r)]) == Approx(expected).epsilon(0.05));
    }
  }
}

namespace {

// The time constant (s) of a first-order step response sampled every period_s: least squares over tau.
double fitted_lag_s(const std::vector<double>& x, double period_s) {
  const double end = x.back(), start = x.front();
  double best = 0.0, best_err = INFINITY;
  for (double tau = 0.001; tau < 0.1; tau += 0.0001) {
    double err = 0.0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double model = end + (start - end) * std::exp(-static_cast<double>(k) * period_s / tau);
      err += (x[k] - model) * (x[k] - model);
    }
    if (err < best_err) best_err = err, best = tau;
  }
  return best;
}

}  // namespace

TEST_CASE("estimation in physics: the calibration finds the body's response lags", "[physics][estimation]") {
  // The truth: robot 1's forward speed and yaw rate after a step of its wheel command, on the
  // default creep floor (docs/estimation.md, "The body's response lag").
  const auto plain = test::load("experiment2.yaml", {"timing.duration_s=10", "snapshots.times_s=[]", "seed=5"});
  std::vector<engine::RunEvent> events;
  const engine::ControllerSetup setup = engine::build_controller(plain);
  engine::RunMetrics metrics(plain, setup.controller->model());
  engine::PhysicsRunStepper sim(plain, setup, events, metrics);
  const auto hold = [&](controller::WheelSpeeds w, int ticks, bool yaw) {
    std::vector<double> out;
    const std::vector<controller::WheelSpeeds> wheels{w, {0.0, 0.0}, {0.0, 0.0}};
    for (int k = 0; k < ticks; ++k) {
      const auto st = sim.run().world().robot(0).state();
      out.push_back(yaw ? st.yaw_rate_radps : st.forward_speed_mps);
      sim.step(wheels);
    }
    return out;
  };
  const double T = plain.timing.control_period_s;
  hold({4.0, 4.0}, 60, false);
  const double speed_lag = fitted_lag_s(hold({6.0, 6.0}, 30, false), T);
  const double turn_lag = fitted_lag_s(hold({5.0, 7.0}, 30, true), T);
  INFO("step response: speed lag " << speed_lag << " s, turn lag " << turn_lag << " s");
  // The scenario's default starting values are these, rounded (docs/estimation.md).
  CHECK(speed_lag == Approx(worlds::EstimationSettings{}.calibration_initial_speed_lag_s).epsilon(0.05));
  CHECK(turn_lag == Approx(worlds::EstimationSettings{}.calibration_initial_turn_lag_s).epsilon(0.05));
  // The calibration on Experiment 2's patrol, from the nominal GRITSbot's starting values.
  const auto s = test::load(
      "experiment2.yaml",
      {"timing.duration_s=60", "snapshots.times_s=[]", "seed=5", "controller.chi_mode=unit_speed",
       "noise.wheel_radius_sigma=0.05", "noise.axle_length_sigma=0.05", "estimation.wheel_calibration=online",
       "estimation.calibration_initial_speed_lag_s=0", "estimation.calibration_initial_turn_lag_s=0"});
  const auto dir = test::fresh_dir("est-lags");
  REQUIRE(test::run(s, engine::RunMode::Physics, dir).ok);
  const test::Csv t = test::read_csv(dir / "timeseries.csv");
  // From 0, the estimates come within 15 % (speed) and 30 % (turn rate) of the step responses
  // (docs/estimation.md: 0.024-0.025 s and 0.013-0.017 s from 40 s on).
  for (const char* r : {"1", "2", "3"}) {
    CAPTURE(r);
    CHECK(column_mean(t, std::string("speed_lag_s_") + r, 40.0) == Approx(speed_lag).epsilon(0.15));
    CHECK(column_mean(t, std::string("turn_lag_s_") + r, 40.0) == Approx(turn_lag).epsilon(0.3));
  }
}

TEST_CASE("estimation at zero noise: the filter returns the measurement", "[physics][estimation]") {
  const auto s = test::load("experiment3.yaml", with(kShort, {"estimation.pose_filter=kalman"}));
  const auto dir = test::fresh_dir("est-exact");
  REQUIRE(test::run(s, engine::RunMode::Physics, dir).ok);
  const test::Csv t = test::read_csv(dir / "timeseries.csv");
  for (const auto& r : t.rows) CHECK(std::stod(r[t.column("filter_error_max_m")]) < 1e-6);
}

TEST_CASE("estimation: wheels from outside are corrected with the calibration, within the limit",
          "[physics][estimation]") {
  const auto s =
      test::load("experiment3.yaml", with(kShort, {"noise.wheel_radius_sigma=0.05", "noise.axle_length_sigma=0.05",
                                                   "estimation.wheel_calibration=online"}));
  std::vector<engine::RunEvent> events;
  const engine::ControllerSetup setup = engine::build_controller(s);
  engine::RunMetrics metrics(s, setup.controller->model());
  engine::PhysicsRunStepper sim(s, setup, events, metrics);
  const std::vector<controller::WheelSpeeds> ahead(3, {6.0, 6.2});
  const std::vector<controller::WheelSpeeds> flat_out(3, {12.5, 12.5});
  bool corrected = false;
  for (int k = 0; k < 150 && !sim.finished(); ++k) {
    sim.step(k % 2 ? std::span<const controller::WheelSpeeds>(ahead)
                   : std::span<const controller::WheelSpeeds>(flat_out));
    for (std::size_t i = 0; i < 3; ++i) {
      const auto& sent = sim.run().world().robot(i).last_command();
      CHECK(std::abs(sent.left_radps) <= 12.5);
      CHECK(std::abs(sent.right_radps) <= 12.5);
      if (k % 2 && (sent.left_radps != 6.0 || sent.right_radps != 6.2)) corrected = true;
    }
  }
  CHECK(corrected);
  CHECK(sim.run().counters().clipped_wheels == 0);  // the corrected command never exceeds the limit
}

TEST_CASE("estimation keys are ignored in kinematic mode, with the warning", "[estimation]") {
  const auto s = test::load("example2.yaml", {"estimation.pose_filter=kalman"});
  CHECK_THAT(worlds::kinematic_mode_warning(s), Catch::Contains("estimation.pose_filter"));
}
