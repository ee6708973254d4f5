#!/usr/bin/env python3
"""Per-call overhead of hybridnav.Simulation.step from Python, at N = 3 and N = 20.

    PYTHONPATH=build/python python3 bench/python_step_overhead.py

For each scenario (Experiment 2, N = 3; scaling/circle20, N = 20) and each way of commanding
(builtin: step(controller_command()); fixed: step(constant wheel speeds)) it times TICKS ticks from
Python and reports the wall time per tick. The C++ cost of the same ticks is bench_simulation
(Google Benchmark, BM_SimulationTick/N/builtin); the overhead of Python is the difference. As a
check inside this script, hybridnav.run() of the same scenario and horizon (the whole loop in C++,
one call, including building the world once) gives the C++ time per tick too. The best of REPEATS rounds is kept (the machine is shared).
"""
import argparse
import pathlib
import time

import numpy as np

import hybridnav

ROOT = pathlib.Path(__file__).resolve().parents[1]
SCENARIOS = {3: ROOT / "scenarios/paper/experiment2.yaml", 20: ROOT / "scenarios/scaling/circle20.yaml"}


def per_tick(fn, ticks, repeats, setup=lambda: None):
    """The best (wall, CPU) seconds per tick over the rounds; CPU time is the process's."""
    best_wall = best_cpu = float("inf")
    for _ in range(repeats):
        setup()  # not timed (reset() rebuilds the Bullet world)
        wall, cpu = time.perf_counter(), time.process_time()
        fn()
        best_wall = min(best_wall, (time.perf_counter() - wall) / ticks)
        best_cpu = min(best_cpu, (time.process_time() - cpu) / ticks)
    return best_wall, best_cpu


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0, help="simulated seconds per round")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    print("wall / CPU microseconds per tick (CPU: the process's time, steadier on a shared machine)")
    print(f"{'N':>3} {'mode':>8} {'Simulation.step':>18} {'run() (C++ loop)':>18}")
    for n, path in SCENARIOS.items():
        scenario = hybridnav.load_scenario(path, {"timing.duration_s": str(args.seconds), "snapshots.times_s": "[]"})
        sim = hybridnav.Simulation(scenario)
        ticks = sim.tick_count

        def builtin():
            while not sim.finished:
                sim.step(sim.controller_command())

        fixed_wheels = np.tile([2.0, 2.2], (n, 1))

        def fixed():
            for _ in range(ticks):
                sim.step(fixed_wheels)

        cpp = per_tick(lambda: hybridnav.run(scenario), ticks, args.repeats)
        py_builtin = per_tick(builtin, ticks, args.repeats, sim.reset)
        py_fixed = per_tick(fixed, ticks, args.repeats, sim.reset)
        fmt = lambda t: f"{t[0] * 1e6:.1f} / {t[1] * 1e6:.1f}"  # noqa: E731
        print(f"{n:>3} {'builtin':>8} {fmt(py_builtin):>18} {fmt(cpp):>18}")
        print(f"{n:>3} {'fixed':>8} {fmt(py_fixed):>18} {'':>18}")
        # The Python side alone: building the observation dict (what step returns) and a call that
        # converts an (N, 2) array and returns one, without physics.
        sim.reset()
        calls = 5000
        def repeat(call):
            def loop():
                for _ in range(calls):
                    call()
            return loop

        obs_cost = per_tick(repeat(sim.observation), calls, args.repeats)
        cmd_cost = per_tick(repeat(sim.controller_command), calls, args.repeats)
        print(f"{n:>3} {'':>8} observation(): {fmt(obs_cost)}, controller_command() (controller included): "
              f"{fmt(cmd_cost)}")


if __name__ == "__main__":
    main()
