// Report outputs through the hybridnav executable, as a user runs them:
//   BM_RenderPlots: `hybridnav render RUN --plots` of the 400 s physics run of Experiment 3 (target < 1 s);
//   BM_RenderVideo: `hybridnav render RUN --video out.mp4 --fps 30` of a 60 s run, 1801 frames at
//                   1280x800 (target < 60 s).
// The runs are made once per program (not timed). Wall-clock time (the command is a child process).

#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace {

namespace fs = std::filesystem;

fs::path root() { return fs::temp_directory_path() / ("hybridnav-bench-report-" + std::to_string(::getpid())); }

void sh(const std::string& command) {
  if (std::system(command.c_str()) != 0) throw std::runtime_error("failed: " + command);
}

const fs::path& run_of(double duration_s) {
  static std::string made[2];
  static fs::path dirs[2];
  const int k = duration_s > 100.0 ? 1 : 0;
  if (made[k].empty()) {
    dirs[k] = root() / ("run-" + std::to_string(static_cast<int>(duration_s)));
    sh(std::string("'") + HYBRIDNAV_BINARY +
       "' run '" HYBRIDNAV_SOURCE_DIR "/scenarios/paper/experiment3.yaml' --quiet --force --out '" + dirs[k].string() +
       "' --set timing.duration_s=" + std::to_string(duration_s) + " --set 'snapshots.times_s=[]'");
    made[k] = "yes";
  }
  return dirs[k];
}

void BM_RenderPlots(benchmark::State& state) {
  const fs::path& run = run_of(400.0);
  const std::string command = std::string("'") + HYBRIDNAV_BINARY + "' render '" + run.string() +
                              "' --plots --quiet --out '" + (root() / "plots").string() + "'";
  for (auto _ : state) sh(command);
  state.counters["plots"] = 7;  // V, distances, gains, chi, wheels, saturation, slip
}

void BM_RenderVideo(benchmark::State& state) {
  const fs::path& run = run_of(60.0);
  const std::string command = std::string("'") + HYBRIDNAV_BINARY + "' render '" + run.string() + "' --video '" +
                              (root() / "video.mp4").string() + "' --fps 30 --quiet";
  for (auto _ : state) sh(command);
  state.counters["frames"] = 1801;
}

struct Cleanup {
  ~Cleanup() {
    std::error_code ec;
    fs::remove_all(root(), ec);
  }
} cleanup;

}  // namespace

BENCHMARK(BM_RenderPlots)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
BENCHMARK(BM_RenderVideo)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_MAIN();
