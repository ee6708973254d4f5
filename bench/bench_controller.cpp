// Cost of one control tick: controller_step = f(x, k), l, rho, the jump test (and a jump when in
// D), (26) and the uniform scaling. N = 3 and 4 are the paper's Examples 2 and 1; larger N are
// robots on a grid, each patrolling its own circle. Also reports heap allocations per tick.
//
//   build/bench/bench_controller

#include "allocation_counter.hpp"
#include "controller/controller_step.hpp"
#include "navigation_test_problems.hpp"

#include <benchmark/benchmark.h>

using namespace hybridnav;
using namespace hybridnav::controller;

namespace {

NavigationProblem problem_for(int n) {
  if (n == 3) return test::example2_problem(true);
  if (n == 4) return test::example1_problem();
  return test::grid_problem(static_cast<std::size_t>(n));
}

void BM_ControlTick(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const NavigationProblem p = problem_for(n);
  const NavigationModel m = test::compile(p);
  ControllerWorkspace ws(m);
  ControllerState s = initial_controller_state(m);
  ControllerCommand cmd = make_command(m);
  const std::vector<double> headings(static_cast<std::size_t>(n), 0.2);
  std::vector<double> x = p.initial_state;
  double t = 1.0;
  std::size_t allocations = 0;
  std::int64_t ticks = 0;
  for (auto _ : state) {
    x[0] += 1e-7;  // a moving state, so nothing is trivially cached
    t += 0.033;
    test::start_counting_allocations();
    controller_step(m, CommandScaling{}, s, {t, x, headings}, s, cmd, ws);
    allocations += test::stop_counting_allocations();
    benchmark::DoNotOptimize(cmd.u.data());
    ++ticks;
  }
  state.counters["robots"] = n;
  state.counters["barrier_factors"] = static_cast<double>(m.factor_count());
  state.counters["allocs_per_tick"] = ticks ? static_cast<double>(allocations) / static_cast<double>(ticks) : 0.0;
}

}  // namespace

BENCHMARK(BM_ControlTick)->Arg(3)->Arg(4)->Arg(10)->Arg(25)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
