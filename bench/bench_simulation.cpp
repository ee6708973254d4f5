// One control tick of a physics run through the stepping facade (engine/simulation.hpp), as the
// Python module's Simulation drives it, for the C++ side of the Python overhead figure
// (bench/python_step_overhead.py times the same ticks from Python). Two ways per scenario:
//   builtin: controller_wheel_speeds() then step() (what `hybridnav run` does each tick);
//   fixed:   step() with constant wheel speeds (a caller's controller, no controller cost).
// Scenarios: the paper's Experiment 2 (N = 3) and scaling/circle20 (N = 20), 10 s (303 ticks) from t = 0
// again and again (as the Python script), so both time the same ticks.
//
//   build/bench/bench_simulation --benchmark_min_time=2

#include "engine/controller_setup.hpp"
#include "engine/simulation.hpp"
#include "worlds/scenario_loader.hpp"

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>

using namespace hybridnav;

namespace {

// Built once per scenario (the auto tuning of circle20 takes seconds).
engine::RunSession& session_for(int n) {
  static std::map<int, std::unique_ptr<engine::RunSession>> sessions;
  auto& s = sessions[n];
  if (!s) {
    const std::string file = n == 3 ? "/scenarios/paper/experiment2.yaml" : "/scenarios/scaling/circle20.yaml";
    const worlds::Scenario sc = worlds::load_scenario_file(std::string(HYBRIDNAV_SOURCE_DIR) + file,
                                                           {worlds::parse_override("timing.duration_s=10")});
    s = std::make_unique<engine::RunSession>(sc, engine::build_controller(sc));
  }
  return *s;
}

void BM_SimulationTick(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool builtin = state.range(1) != 0;
  engine::RunSession& session = session_for(n);
  session.reset();
  const std::vector<controller::WheelSpeeds> fixed(static_cast<std::size_t>(n), controller::WheelSpeeds{2.0, 2.2});
  for (auto _ : state) {
    if (session.simulation().finished()) {
      state.PauseTiming();
      session.reset();
      state.ResumeTiming();
    }
    if (builtin)
      session.step(session.controller_wheel_speeds());
    else
      session.step(fixed);
  }
  state.SetLabel(builtin ? "builtin controller" : "fixed wheel speeds");
}

}  // namespace

BENCHMARK(BM_SimulationTick)->ArgsProduct({{3, 20}, {1, 0}})->ArgNames({"N", "builtin"})->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
