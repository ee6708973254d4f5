// RunSession (what the Python module's Simulation wraps): the controller at a hypothetical
// observation changes nothing, even where it fails; a failure at the run's own measurement fails
// the session until reset().

#include "engine/simulation.hpp"
#include "engine_test_support.hpp"

#include <catch2/catch.hpp>

#include <stdexcept>
#include <vector>

using namespace hybridnav;
using namespace hybridnav::test;

namespace {

// Obstacle s1 moved to |x| = 1 with a field that overflows beyond it: the hybrid controller
// returns a non-finite velocity for a robot past x = 1.
worlds::Scenario overflowing() {
  return load("experiment2.yaml",
              {"timing.duration_s=10", "snapshots.times_s=[]", "obstacles[1].boundary=1e300*x^32 - 1e300"});
}

void step_builtin(engine::RunSession& s) {
  const auto w = s.controller_wheel_speeds();
  s.step(std::vector<controller::WheelSpeeds>(w.begin(), w.end()));
}

std::vector<double> measured_positions(const engine::RunSession& s) {
  const auto p = s.mode() == engine::RunMode::Physics ? s.simulation().run().measured_positions()
                                                      : s.kinematic().run().positions();
  return {p.begin(), p.end()};
}

std::vector<double> measured_headings(const engine::RunSession& s) {
  const auto h =
      s.mode() == engine::RunMode::Physics ? s.simulation().run().measured_headings() : s.kinematic().run().headings();
  return {h.begin(), h.end()};
}

}  // namespace

TEST_CASE("simulation session: the controller at a hypothetical observation changes nothing", "[simulation][errors]") {
  for (const auto mode : {engine::RunMode::Physics, engine::RunMode::Kinematic}) {
    CAPTURE(static_cast<int>(mode));
    const worlds::Scenario sc = overflowing();
    engine::RunSession sim(sc, engine::build_controller(sc), mode);
    engine::RunSession twin(sc, engine::build_controller(sc), mode);
    step_builtin(sim);
    step_builtin(twin);
    sim.sense();
    std::vector<double> past = measured_positions(sim);
    past[4] = 1.2;  // robot 3 beyond the moved obstacle
    const std::vector<double> headings = measured_headings(sim);
    CHECK_THROWS_AS(sim.controller_wheel_speeds(past, headings), std::invalid_argument);
    CHECK_THROWS_WITH(sim.controller_wheel_speeds(past, headings),
                      Catch::Contains("non-finite velocity") && Catch::Contains("the run is unchanged"));
    CHECK_FALSE(sim.failed());
    // A successful hypothetical decision, then the current one: the run is the twin's, bit for bit.
    std::vector<double> near = measured_positions(sim);
    for (double& v : near) v += 0.1;
    sim.controller_wheel_speeds(near, headings);
    for (int k = 0; k < 5; ++k) {
      step_builtin(sim);
      step_builtin(twin);
    }
    CHECK(sim.trajectory().values == twin.trajectory().values);
    CHECK(sim.events().size() == twin.events().size());
    CHECK(sim.summary().status == twin.summary().status);
  }
}

TEST_CASE("simulation session: a failure at the run's own measurement fails it until reset", "[simulation][errors]") {
  for (const auto mode : {engine::RunMode::Physics, engine::RunMode::Kinematic}) {
    CAPTURE(static_cast<int>(mode));
    const worlds::Scenario sc = overflowing();
    engine::RunSession sim(sc, engine::build_controller(sc), mode);
    const std::vector<double> push{0, 0, 0, 0, 0.2, 0};  // robot 3 drives in +x, past x = 1
    for (int k = 0; k < 200 && measured_positions(sim)[4] < 1.05; ++k) sim.step_single_integrator(push);
    REQUIRE(measured_positions(sim)[4] >= 1.05);
    CHECK_FALSE(sim.failed());
    // The measurement passed as "given poses" is the run's own: the failure is the run's.
    CHECK_THROWS_AS(sim.controller_wheel_speeds(measured_positions(sim), measured_headings(sim)), engine::RunAborted);
    CHECK(sim.failed());
    CHECK_THAT(sim.error(), Catch::Contains("non-finite velocity"));
    CHECK_THROWS_WITH(sim.step_single_integrator(push), Catch::Contains("failed earlier"));
    CHECK_THROWS_AS(sim.step_single_integrator(push), engine::RunAborted);
    CHECK(sim.summary().status == engine::RunStatus::Failed);
    sim.reset();
    CHECK_FALSE(sim.failed());
    step_builtin(sim);
    CHECK(sim.tick() == 1);
  }
}
