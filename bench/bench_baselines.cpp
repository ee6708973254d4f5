// Whole physics runs of the 8-robot antipodal swap (scenarios/baselines/swap8.yaml, 30 simulated
// seconds, no snapshots) with each controller: the real-time factor of the hybrid controller,
// the barrier certificates and ORCA under the same loop (sense, control, actuate, Bullet, log).
//
//   build/bench/bench_baselines

#include "engine/controller_setup.hpp"
#include "engine/run.hpp"
#include "worlds/scenario_loader.hpp"

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

using namespace hybridnav;

namespace {

const char* kTypes[] = {"hybrid", "barrier_certificate", "orca"};

void BM_Swap8Physics(benchmark::State& state) {
  const std::string type = kTypes[state.range(0)];
  constexpr double kDuration = 30.0;
  const worlds::Scenario s = worlds::load_scenario_file(
      std::string(HYBRIDNAV_SOURCE_DIR) + "/scenarios/baselines/swap8.yaml",
      {worlds::parse_override("controller.type=" + type), worlds::parse_override("timing.duration_s=30"),
       worlds::parse_override("snapshots.times_s=[]")});
  const engine::ControllerSetup setup = engine::build_controller(s);
  const auto out = std::filesystem::temp_directory_path() / ("hybridnav-bench-swap8-" + type);
  engine::RunSettings settings;
  settings.out_dir = out;
  settings.force = true;
  for (auto _ : state) {
    const engine::RunResult r = engine::run_scenario(s, setup, engine::RunMode::Physics, settings);
    if (!r.ok) state.SkipWithError(r.error.c_str());
  }
  state.SetLabel(type);
  state.counters["real_time_factor"] = benchmark::Counter(kDuration, benchmark::Counter::kIsIterationInvariantRate);
  std::filesystem::remove_all(out);
}

}  // namespace

BENCHMARK(BM_Swap8Physics)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
