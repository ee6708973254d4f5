// Loads a scenario, builds its controller and steps a short physics run through the installed
// hybridnav libraries, then runs it through the run pipeline into the folder argv[2] (with its
// snapshots); prints one line for tests/package/install_and_consume.cmake.
#include "controller/controller.hpp"
#include "engine/controller_setup.hpp"
#include "engine/run_pipeline.hpp"
#include "engine/simulation.hpp"
#include "pictures/run_folder_pictures.hpp"
#include "worlds/scenario_loader.hpp"

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  namespace hn = hybridnav;
  const hn::worlds::Scenario s = hn::worlds::load_scenario_file(argv[1], {{"timing.duration_s", "0.3"}});
  hn::engine::RunSession session(s, hn::engine::build_controller(s));
  while (!session.simulation().finished()) session.step(session.controller_wheel_speeds());
  const auto summary = session.summary();
  hn::engine::RunRequest request;
  request.out = argv[2];
  request.pictures = hn::pictures::draw_run_folder_pictures;
  const hn::engine::PipelineResult run = hn::engine::run_pipeline(s, request);
  std::printf("consumer: %zu robots, %llu ticks, %s controller, V %g, pipeline %s, %zu snapshots\n", s.robots.size(),
              static_cast<unsigned long long>(session.simulation().run().tick()),
              std::string(hn::controller::to_string(summary.controller.value())).c_str(), session.metrics().last_V(),
              run.ok() ? "ok" : "failed", run.snapshots.size());
  return 0;
}
