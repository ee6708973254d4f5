// The barrier certificates' pipelines (controller.barrier_certificate.pipeline) on swap8: each
// keeps the points its barrier acts on at least its own radius apart at every tick, and the
// combination that fed P's velocity into a map of the axle midpoint (si_to_uni with a filter on
// P) is refused with the key's place. Also the Robotarium integration's threshold and step.

#include "engine_test_support.hpp"

#include "controller/robotarium.hpp"
#include "engine/kinematic_loop.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace hybridnav;

namespace {

worlds::Scenario swap8(std::vector<std::string> sets) {
  sets.push_back("snapshots.times_s=[]");
  std::vector<worlds::ScenarioOverride> overrides;
  for (const auto& s : sets) overrides.push_back(worlds::parse_override(s));
  return worlds::load_scenario_file(std::string(HYBRIDNAV_SOURCE_DIR) + "/scenarios/baselines/swap8.yaml", overrides);
}

// The least distance over all ticks between the points the barrier acts on: P, the axle
// midpoints, or the axle midpoints' projections d ahead.
double least_barrier_distance(const worlds::Scenario& s, double projection_m) {
  const engine::ControllerSetup setup = engine::build_controller(s);
  engine::CsvWriter csv(std::filesystem::path(), engine::kinematic_trajectory_columns(), nullptr);
  std::vector<engine::RunEvent> events;
  engine::RunMetrics metrics(s, *setup.model);
  engine::SampledKinematicRun run(s, setup, csv, events, metrics);
  const std::size_t n = s.robots.size();
  const auto pipeline = s.controller.barrier_certificate.pipeline;
  double least = std::numeric_limits<double>::infinity();
  std::vector<double> p(2 * n);
  while (!run.finished()) {
    run.sense_tick();
    for (std::size_t i = 0; i < n; ++i) {
      const double th = run.headings()[i];
      if (pipeline == controller::BarrierPipeline::Hybridnav) {
        p[2 * i] = run.positions()[2 * i];
        p[2 * i + 1] = run.positions()[2 * i + 1];
      } else {
        run.axle_position(i, p[2 * i], p[2 * i + 1]);
        p[2 * i] += projection_m * std::cos(th);
        p[2 * i + 1] += projection_m * std::sin(th);
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        least = std::min(least, std::hypot(p[2 * i] - p[2 * j], p[2 * i + 1] - p[2 * j + 1]));
      }
    }
    if (run.finished()) break;
    run.step();
  }
  return least;
}

}  // namespace

TEST_CASE("every barrier pipeline keeps its points its own radius apart on swap8", "[baselines][pipelines]") {
  // The QP holds the barrier at each tick; between ticks the robots move on arcs (sampled) or
  // Euler steps (robotarium) for 33 ms, which may cut a distance by a few millimetres: 3 mm.
  constexpr double kTolerance = 3e-3;
  struct Case {
    const char* pipeline;
    const char* integrator;
    double projection_m;  // the barrier's points: axle + d e(theta) (robotarium_unicycle), else 0
  };
  for (const Case c :
       {Case{"hybridnav", "sampled", 0.0}, Case{"robotarium", "sampled", 0.0}, Case{"robotarium", "robotarium", 0.0},
        Case{"robotarium_unicycle", "sampled", 0.03}, Case{"robotarium_unicycle", "robotarium", 0.03}}) {
    INFO(c.pipeline << " pipeline, " << c.integrator << " integrator");
    const auto s = swap8({"controller.type=barrier_certificate", "controller.barrier_certificate.safety_radius_m=0.15",
                          std::string("controller.barrier_certificate.pipeline=") + c.pipeline,
                          std::string("kinematic.integrator=") + c.integrator, "timing.duration_s=45"});
    const double radius = 0.15 + 2.0 * c.projection_m;  // rps's uni barrier: r + 2 d on the projections
    CHECK(least_barrier_distance(s, c.projection_m) >= radius - kTolerance);
  }
}

TEST_CASE("si_to_uni is refused where the safety filter acts on P, with the key's place", "[baselines][pipelines]") {
  for (const char* type : {"barrier_certificate", "orca"}) {
    INFO(type);
    try {
      swap8({std::string("controller.type=") + type, "controller.unicycle_map=si_to_uni"});
      FAIL("loaded");
    } catch (const worlds::ScenarioError& e) {
      const std::string what = e.what();
      CHECK_THAT(what, Catch::Contains("controller.unicycle_map") && Catch::Contains("axle midpoint") &&
                           Catch::Contains("pipeline: robotarium"));
    }
  }
  // The robotarium pipeline maps by si_to_uni at the axle midpoint: accepted.
  CHECK_NOTHROW(swap8({"controller.type=barrier_certificate", "controller.unicycle_map=si_to_uni",
                       "controller.barrier_certificate.pipeline=robotarium"}));
}

TEST_CASE("the robotarium integrator refuses what rps does not step, at the key written", "[kinematic][robotarium]") {
  CHECK_THROWS_WITH(swap8({"kinematic.integrator=robotarium", "timing.control_period_s=0.02"}),
                    Catch::Contains("timing.control_period_s") && Catch::Contains("0.033"));
  CHECK_THROWS_WITH(swap8({"kinematic.integrator=robotarium", "kinematic.model=point"}),
                    Catch::Contains("kinematic.model") && Catch::Contains("unicycle"));
}

TEST_CASE("rps's threshold clips each wheel at 12.5 rad/s and its step is forward Euler", "[kinematic][robotarium]") {
  using controller::UnicycleCommand;
  // 0.3 m/s straight: both wheels 18.75 rad/s, clipped to 12.5: 0.2 m/s.
  const UnicycleCommand fast = controller::robotarium_threshold({0.3, 0.0});
  CHECK(fast.v_mps == Approx(0.2).epsilon(1e-15));
  CHECK(fast.omega_radps == 0.0);
  CHECK(controller::robotarium_exceeds_wheel_limit({0.3, 0.0}));
  // Within the limits the command comes back (to round-off).
  const UnicycleCommand slow = controller::robotarium_threshold({0.1, 1.0});
  CHECK(slow.v_mps == Approx(0.1).epsilon(1e-14));
  CHECK(slow.omega_radps == Approx(1.0).epsilon(1e-14));
  // A pure turn at 5 rad/s asks 17.2 rad/s of each wheel (base 0.11 m): clipped to 12.5 rad/s.
  const UnicycleCommand spin = controller::robotarium_threshold({0.0, 5.0});
  CHECK(spin.omega_radps == Approx(12.5 * 0.016 * 2 / 0.11).epsilon(1e-14));
  double x = 0.0, y = 0.0, th = 3.1;
  controller::robotarium_euler_step(x, y, th, {0.1, 2.0}, 0.033);
  CHECK(x == Approx(0.0033 * std::cos(3.1)).epsilon(1e-15));
  CHECK(y == Approx(0.0033 * std::sin(3.1)).epsilon(1e-15));
  CHECK(th == Approx(3.1 + 0.066 - 2 * M_PI).epsilon(1e-14));  // wrapped to (-pi, pi]
}
