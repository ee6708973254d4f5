// Cost of bare Bullet stepping of the physics world: N robots on a grid, each driving a constant
// arc, for the reference (multibody robot, 16 substeps of 0.033 s, 10 iterations; Coulomb and
// creep contact), the fast profile (rigid-body robot, 8 substeps, 5 iterations, creep) and other
// candidates. Reports the time per step and per robot-step and the real-time factor (simulated s
// per CPU s).
//
//   build-physics/bench/bench_physics --benchmark_min_time=2

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <memory>
#include <string>

#include "robots/physics_world.hpp"

namespace {

using hybridnav::robots::PhysicsWorld;
using hybridnav::robots::PhysicsWorldSettings;

// Robots on a square grid with `spacing` between start points, all facing +x. Each drives a
// circle of radius 0.26 m (wheels 4 and 6 rad/s) centred 0.26 m to its left, so neighbouring
// circles (swept width 2 * (0.26 + 0.055) = 0.63 m) never touch and nobody reaches a wall: the
// steps measure driving robots without robot-robot or wall contacts.
hybridnav::robots::PhysicsWorldSettings grid_config(int n) {
  constexpr double spacing = 0.7;
  constexpr double margin = 0.7;  // start point to wall, beyond the swept circle
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const double half = 0.5 * spacing * (side - 1) + margin;
  hybridnav::robots::PhysicsWorldSettings c;
  c.arena.x_min_m = -half;
  c.arena.x_max_m = half;
  c.arena.y_min_m = -half;
  c.arena.y_max_m = half;
  for (int i = 0; i < n; ++i) {
    const double x = -half + margin + spacing * (i % side);
    const double y = -half + margin + spacing * (i / side);
    std::string name = "r";
    name += std::to_string(i);
    c.robots.push_back({name, {}, {x, y, 0.0}});
  }
  return c;
}

// Args: robots, substeps per 0.033 s control period, solver iterations, contact model
// (0 Coulomb, 1 creep), robot body (0 multibody, 1 rigid, 2 planar). Time per Bullet step;
// real_time_factor = simulated s per wall s.
void BM_PhysicsStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  hybridnav::robots::PhysicsWorldSettings config = grid_config(n);
  config.dt_s = 0.033 / static_cast<double>(state.range(1));
  config.solver_iterations = static_cast<int>(state.range(2));
  config.ground.contact_model =
      state.range(3) == 0 ? hybridnav::worlds::WheelContactModel::Coulomb : hybridnav::worlds::WheelContactModel::Creep;
  using hybridnav::robots::BodyModel;
  config.body_model = state.range(4) == 0   ? BodyModel::Multibody
                      : state.range(4) == 1 ? BodyModel::Rigid
                                            : BodyModel::Planar;
  auto world = std::make_unique<hybridnav::robots::PhysicsWorld>(config);
  for (std::size_t i = 0; i < world->robot_count(); ++i) world->robot(i).command_wheel_speeds(4.0, 6.0);
  for (int k = 0; k < 100; ++k) world->step();  // past the start-up transient
  std::size_t contacts = 0;
  for (auto _ : state) {
    world->step();
    contacts += world->contacts().size();
    benchmark::DoNotOptimize(world->robot(0).pose());
  }
  const double dt = world->dt_s();
  state.counters["robots"] = n;
  state.counters["us_per_robot_step"] =
      benchmark::Counter(1e-6 * n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["real_time_factor"] = benchmark::Counter(dt, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["contacts_per_step"] =
      benchmark::Counter(static_cast<double>(contacts), benchmark::Counter::kAvgIterations);
}

// Reference (multibody, 16 substeps, 10 iterations, Coulomb and creep), the fast profile (rigid
// body, 8 substeps, 5 iterations) and other candidates side by side (docs/physics.md).
void physics_args(benchmark::internal::Benchmark* b) {
  for (int n : {4, 20, 100}) {
    b->Args({n, 16, 10, 0, 0});
    b->Args({n, 16, 10, 1, 0});  // the reference profile
    b->Args({n, 8, 10, 1, 0});   // the former fast profile (multibody at 8 substeps)
    b->Args({n, 8, 5, 1, 1});    // the fast profile
    b->Args({n, 8, 10, 1, 1});   // rigid body at 10 iterations
    b->Args({n, 8, 5, 1, 2});    // planar body: misses the replay criterion at reversals
  }
  b->ArgNames({"robots", "substeps", "iterations", "creep", "body"});
}

}  // namespace

BENCHMARK(BM_PhysicsStep)->Apply(physics_args)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
