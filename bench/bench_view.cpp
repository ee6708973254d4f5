// What `hybridnav run --live` costs the run itself: the same run with and without the live
// observer (every output sample formatted as JSON and appended to the feed the server reads), on
// the run's thread, in process. Experiment 3 (N = 3, physics) and
// circle20 (N = 20, sampled kinematic), 60 simulated seconds each, each writing its run folder (a
// temporary one) as `hybridnav run` does. Compare the CPU time column:
// wall time on the shared machine moves with its load. The browser page, a separate process,
// is not in these figures (bench/view_page.js measures the whole, wall clock).
//
//   build/bench/bench_view --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true

#include "engine/controller_setup.hpp"
#include "engine/run.hpp"
#include "view/live_observer.hpp"
#include "worlds/scenario_loader.hpp"
#include "worlds/scenario_overrides.hpp"

#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <string>

using namespace hybridnav;

namespace {

void run(benchmark::State& state, const char* file, engine::RunMode mode) {
  const bool live = state.range(0) != 0;
  const worlds::Scenario s = worlds::load_scenario_file(
      std::string(HYBRIDNAV_SOURCE_DIR) + "/" + file,
      {worlds::parse_override("timing.duration_s=60"), worlds::parse_override("snapshots.times_s=[]")});
  const engine::ControllerSetup setup = engine::build_controller(s);
  std::size_t samples = 0;
  for (auto _ : state) {
    auto feed = std::make_shared<view::LiveFeed>();
    view::LiveObserver observer(feed);
    engine::RunSettings settings;
    settings.out_dir =
        std::filesystem::temp_directory_path() / "hybridnav-bench-view";  // a run as `hybridnav run` writes it
    settings.force = true;
    if (live) settings.observers.push_back(&observer);
    const engine::RunResult r = engine::run_scenario(s, setup, mode, settings);
    benchmark::DoNotOptimize(r.summary.sim_time_s);
    samples = feed->size();
  }
  state.counters["live_samples"] = static_cast<double>(samples);
  state.counters["real_time_factor"] =
      benchmark::Counter(60.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_Experiment3(benchmark::State& state) {
  run(state, "scenarios/paper/experiment3.yaml", engine::RunMode::Physics);
}
void BM_Circle20(benchmark::State& state) { run(state, "scenarios/scaling/circle20.yaml", engine::RunMode::Kinematic); }

}  // namespace

BENCHMARK(BM_Experiment3)->ArgName("live")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_Circle20)->ArgName("live")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

BENCHMARK_MAIN();
