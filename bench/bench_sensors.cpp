// The cost of the Robotarium's sensors in a physics run driven from outside (controller.type
// external, N robots on a grid with one segment, constant wheel speeds):
//   Tick:          RunSession::step (physics, the encoder and IMU update included);
//   TickDistances: the same plus distances(): 7 N Bullet ray tests and rps's noise;
//   SensorUpdate:  RobotSensors::update alone (encoders, IMU);
//   RangeGeometry: worlds::range_geometry, rps's formulas (what robotarium_range_geometry runs).
//
//   build/bench/bench_sensors --benchmark_min_time=1

#include "engine/controller_setup.hpp"
#include "engine/robot_sensors.hpp"
#include "engine/simulation.hpp"
#include "worlds/robotarium_sensors.hpp"
#include "worlds/scenario_loader.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <string>

using namespace hybridnav;

namespace {

worlds::Scenario grid(int n) {
  std::string robots;
  for (int i = 0; i < n; ++i) {
    const int row = i / 5;  // five robots a row
    robots += "  - {x_m: " + std::to_string(-1.2 + 0.6 * (i % 5)) + ", y_m: " + std::to_string(-0.6 + 0.4 * row) +
              ", theta_rad: " + std::to_string(0.3 * i) + ", lookahead_m: 0.025}\n";
  }
  return worlds::load_scenario_text("version: 1\ncontroller: {type: external}\ntiming: {duration_s: 10}\nrobots:\n" +
                                        robots + "segments:\n  - {from_m: [-1.5, 0.9], to_m: [1.5, 0.9]}\n",
                                    "<bench>");
}

engine::RunSession& session_for(int n) {
  static std::map<int, std::unique_ptr<engine::RunSession>> sessions;
  auto& s = sessions[n];
  if (!s) {
    const worlds::Scenario sc = grid(n);
    s = std::make_unique<engine::RunSession>(sc, engine::build_controller(sc));
  }
  return *s;
}

void tick(benchmark::State& state, bool distances) {
  const int n = static_cast<int>(state.range(0));
  engine::RunSession& session = session_for(n);
  session.reset();
  const std::vector<controller::WheelSpeeds> wheels(static_cast<std::size_t>(n), controller::WheelSpeeds{2.0, 2.6});
  for (auto _ : state) {
    if (session.finished()) {
      state.PauseTiming();
      session.reset();
      state.ResumeTiming();
    }
    session.step(wheels);
    if (distances) benchmark::DoNotOptimize(session.distances().data());
  }
}

void BM_Tick(benchmark::State& state) { tick(state, false); }
void BM_TickDistances(benchmark::State& state) { tick(state, true); }

void BM_SensorUpdate(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  engine::RunSession& session = session_for(n);
  session.reset();
  engine::RobotSensors sensors(session.scenario());
  sensors.start(session.simulation().run().world());
  for (auto _ : state) sensors.update(session.simulation().run().world(), 0.033);
}

void BM_RangeGeometry(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  std::vector<double> poses;
  for (std::size_t i = 0; i < n; ++i) poses.insert(poses.end(), {std::sin(1.3 * i), 0.8 * std::cos(0.7 * i), 0.5 * i});
  const std::vector<worlds::WallSegment> segments = {{-1.5, 0.9, 1.5, 0.9}, {0.5, -1, 0.5, 0}, {-1, -0.5, 0, -0.2}};
  std::vector<double> out(7 * n);
  for (auto _ : state) {
    worlds::range_geometry(worlds::RangeSensorModel{}, poses, segments, out);
    benchmark::DoNotOptimize(out.data());
  }
}

}  // namespace

BENCHMARK(BM_Tick)->Arg(3)->Arg(20)->ArgName("N")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TickDistances)->Arg(3)->Arg(20)->ArgName("N")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SensorUpdate)->Arg(3)->Arg(20)->ArgName("N")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RangeGeometry)->Arg(3)->Arg(20)->ArgName("N")->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
