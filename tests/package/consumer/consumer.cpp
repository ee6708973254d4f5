// Loads a scenario, builds its controller and steps a short physics run through the installed
// hybridnav libraries; prints one line for tests/package/install_and_consume.cmake.
#include "controller/controller.hpp"
#include "engine/controller_setup.hpp"
#include "engine/simulation.hpp"
#include "worlds/scenario_loader.hpp"

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  namespace hn = hybridnav;
  const hn::worlds::Scenario s = hn::worlds::load_scenario_file(argv[1], {{"timing.duration_s", "0.3"}});
  hn::engine::SimulationSession session(s, hn::engine::build_controller(s));
  while (!session.simulation().finished()) session.step(session.controller_wheel_speeds());
  const auto summary = session.summary();
  std::printf("consumer: %zu robots, %llu ticks, %s controller, V %g\n", s.robots.size(),
              static_cast<unsigned long long>(session.simulation().run().tick()),
              std::string(hn::controller::to_string(summary.controller.value())).c_str(), session.metrics().last_V());
  return 0;
}
