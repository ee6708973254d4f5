// Real-time factor of the physics mode (sense, control, actuate, Bullet steps, log) against bare
// Bullet stepping of the same world driven by the same wheel commands (replayed from the loop's
// own trajectory.csv, so both step identical motions), for the reference physics profile
// (multibody robots, 16 substeps, 10 iterations; second argument 0) and the fast one (rigid-body
// robots, 8 substeps, 5 iterations; second argument 1), side by side, both with the default creep
// contact. Scenarios: the paper's Example 2 (3 robots) and N = 4, 20,
// 100 robots on a grid, each patrolling its own circle. Reported: simulated seconds per wall
// second (real_time_factor, from wall time: on a loaded machine compare the CPU time column
// too); the overhead ratio loop / bare is the ratio of the two.
//
//   build/bench/bench_loop --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true

#include "engine/controller_setup.hpp"
#include "engine/physics_run.hpp"
#include "engine/run.hpp"
#include "worlds/scenario_loader.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace hybridnav;

namespace {

// N robots on a grid, 0.8 m apart, each to patrol a circle of radius 0.25 m around its start.
std::string grid_scenario(int n, double duration_s) {
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const double half = 0.4 * side + 0.6;
  std::ostringstream y;
  y << "version: 1\nname: grid" << n << "\n";
  y << "arena: {x_min_m: " << -half << ", x_max_m: " << half << ", y_min_m: " << -half << ", y_max_m: " << half
    << "}\n";
  y << "robots:\n";
  for (int i = 0; i < n; ++i) {
    const double cx = -half + 0.6 + 0.8 * (i % side) + 0.1;
    const double cy = -half + 0.6 + 0.8 * (i / side);
    y << "  - {x_m: " << cx + 0.25 << ", y_m: " << cy << ", theta_rad: pi/2}\n";
  }
  y << "patrol:\n";
  for (int i = 0; i < n; ++i) {
    const double cx = -half + 0.6 + 0.8 * (i % side) + 0.1;
    const double cy = -half + 0.6 + 0.8 * (i / side);
    y << "  - {robots: [" << i + 1 << "], polynomials: [\"(x - " << cx << ")^2 + (y - " << cy << ")^2 - 1/16\"]}\n";
  }
  y << "controller: {gamma1: {min: 1, max: 1000, initial: 1}, gamma2: {min: 0.001, max: 1, initial: 0.01}}\n";
  y << "timing: {duration_s: " << duration_s << ", output_period_s: 0.1}\n";
  return y.str();
}

worlds::Scenario scenario_for(int n, double duration_s, bool fast) {
  const std::vector<worlds::ScenarioOverride> sets = {
      worlds::parse_override("timing.duration_s=" + std::to_string(duration_s)),
      worlds::parse_override(std::string("timing.physics_profile=") + (fast ? "fast" : "reference"))};
  if (n == 3) {
    return worlds::load_scenario_file(std::string(HYBRIDNAV_SOURCE_DIR) + "/scenarios/paper/example2.yaml", sets);
  }
  return worlds::load_scenario_text(grid_scenario(n, duration_s), "grid.yaml", sets);
}

// Simulated seconds per run: long enough that the per-run fixed costs (output folder, scenario.yaml
// of 100 robots, summary) stay a few percent of the stepping, short enough for the slow reference
// at N = 100 (about 4 s a run).
double duration_for(int n) { return n <= 4 ? 30.0 : 6.0; }

// Runs s in physics mode once per iteration into a scratch folder named after tag, and reports the
// robots and the real-time factor (simulated duration_s per iteration).
void measure_physics_runs(benchmark::State& state, const worlds::Scenario& s, int n, double duration_s,
                          const std::string& tag) {
  const engine::ControllerSetup setup = engine::build_controller(s);
  const auto out = std::filesystem::temp_directory_path() / ("hybridnav-bench-" + tag + "-" + std::to_string(n));
  engine::RunSettings settings;
  settings.out_dir = out;
  settings.force = true;
  for (auto _ : state) {
    const engine::RunResult r = engine::run_scenario(s, setup, engine::RunMode::Physics, settings);
    if (!r.ok) state.SkipWithError(r.error.c_str());
  }
  state.counters["robots"] = n;
  state.counters["real_time_factor"] = benchmark::Counter(duration_s, benchmark::Counter::kIsIterationInvariantRate);
  std::filesystem::remove_all(out);
}

void BM_PhysicsLoop(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double duration = duration_for(n);
  const worlds::Scenario s = scenario_for(n, duration, state.range(1) != 0);
  measure_physics_runs(state, s, n, duration, "loop");
}

// The estimation layer's cost: the same scenario (fast profile, 10 mm pose noise, 5 % calibration
// errors) without (second argument 0) and with the pose filter and the online calibration (1).
// The rate is from CPU time (this benchmark does not use real time), steadier on a shared machine.
void BM_PhysicsLoopEstimation(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double duration = duration_for(n);
  worlds::Scenario s = scenario_for(n, duration, true);
  s.noise.sensing.pose_sigma_m = 0.01;
  s.noise.calibration.wheel_radius_sigma = s.noise.calibration.axle_length_sigma = 0.05;
  if (state.range(1) != 0) {
    s.estimation.pose_filter = worlds::EstimationSettings::PoseFilter::Kalman;
    s.estimation.wheel_calibration = worlds::EstimationSettings::WheelCalibration::Online;
  }
  measure_physics_runs(state, s, n, duration, "estimation");
}

struct Recording {
  std::vector<std::vector<std::pair<double, double>>> commands;  ///< [tick][robot] = (left, right)
  std::vector<std::pair<double, double>> final_axles;            ///< the loop's last axle positions
};

// The wheel commands of every tick of one loop run, and where the robots ended.
Recording recorded_commands(const worlds::Scenario& base, int n) {
  worlds::Scenario s = base;
  s.timing.output_period_s = s.timing.control_period_s;  // a trajectory row every tick
  const engine::ControllerSetup setup = engine::build_controller(s);
  const auto out = std::filesystem::temp_directory_path() / ("hybridnav-bench-record-" + std::to_string(n));
  engine::RunSettings settings;
  settings.out_dir = out;
  settings.force = true;
  engine::run_scenario(s, setup, engine::RunMode::Physics, settings);
  std::ifstream in(out / "trajectory.csv");
  std::string line;
  std::getline(in, line);  // header: wheel_cmd_left_radps, wheel_cmd_right_radps are columns 15, 16
  Recording rec;
  rec.final_axles.resize(static_cast<std::size_t>(n));
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string field;
    while (std::getline(ls, field, ',')) f.push_back(field);
    const int robot = std::stoi(f[1]);
    if (robot == 1) rec.commands.emplace_back();
    rec.commands.back().emplace_back(std::stod(f[14]), std::stod(f[15]));
    rec.final_axles[static_cast<std::size_t>(robot - 1)] = {std::stod(f[7]), std::stod(f[8])};
  }
  rec.commands.pop_back();  // the last row is the end of the run: no step follows it
  std::filesystem::remove_all(out);
  return rec;
}

void BM_BareBullet(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double duration = duration_for(n);
  const worlds::Scenario s = scenario_for(n, duration, state.range(1) != 0);
  const Recording rec = recorded_commands(s, n);
  double deviation = 0.0;
  for (auto _ : state) {
    robots::PhysicsWorld world(engine::physics_config(s));
    for (const auto& tick : rec.commands) {
      for (std::size_t i = 0; i < world.robot_count(); ++i)
        world.robot(i).command_wheel_speeds(tick[i].first, tick[i].second);
      for (int k = 0; k < s.timing.physics_substeps; ++k) world.step();
    }
    for (std::size_t i = 0; i < world.robot_count(); ++i) {
      const auto p = world.robot(i).pose();
      deviation = std::max(deviation, std::hypot(p.x_m - rec.final_axles[i].first, p.y_m - rec.final_axles[i].second));
    }
  }
  state.counters["replay_deviation_m"] = deviation;  // 0: the replay stepped the very same motion
  state.counters["robots"] = n;
  state.counters["real_time_factor"] = benchmark::Counter(duration, benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

// Args: robots, profile (0 reference, 1 fast).
void loop_args(benchmark::internal::Benchmark* b) {
  for (int n : {3, 4, 20, 100}) {
    b->Args({n, 0});
    b->Args({n, 1});
  }
  b->ArgNames({"robots", "fast"});
}

BENCHMARK(BM_PhysicsLoop)->Apply(loop_args)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BareBullet)->Apply(loop_args)->Unit(benchmark::kMillisecond)->UseRealTime();
// Args: robots, estimation (0 none, 1 pose filter and online calibration).
BENCHMARK(BM_PhysicsLoopEstimation)
    ->ArgsProduct({{3, 20}, {0, 1}})
    ->ArgNames({"robots", "estimation"})
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
