#!/usr/bin/env python3
"""Benchmark of `hybridnav export robotarium` (issue 22): the export of Experiment 3 (wall time of
the whole command) and the exported hybrid controller's step in numpy, run in rps, at N = 3
(Experiment 3) and N = 20 (a 20-robot patrol with the product barrier), against the Robotarium's
33 ms iteration.

    MPLBACKEND=Agg /usr/bin/python3 bench/robotarium_export.py [--iterations 300] [--repeats 5]

Prints a JSON line per figure. rps from ../shared/robotarium_python_simulator (HYBRIDNAV_RPS_DIR).
"""
import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(SOURCE_DIR / "tests" / "python"))
import robotarium_export_check as check  # noqa: E402


def twenty_robots(path):
    """20 robots on a 5 x 4 grid patrolling one ellipse, the paper's product barrier."""
    robots = "\n".join(f"  - {{x_m: {-1.0 + 0.5 * (i % 5):.2f}, y_m: {-0.6 + 0.4 * (i // 5):.2f}, theta_rad: 0}}"
                       for i in range(20))
    path.write_text(
        "version: 1\nname: ellipse20\nrobot_defaults: {collision_radius_m: 0.08, lookahead_m: 0.05}\n"
        f"robots:\n{robots}\n"
        "patrol:\n  - {robots: all, polynomials: [\"x^2/1.69 + y^2/0.64 - 1\"]}\n"
        "obstacles:\n"
        "  - {name: east, boundary: \"x - 1.5\", free_side: initial}\n"
        "  - {name: west, boundary: \"x + 1.5\", free_side: initial}\n"
        "controller: {mu: 0.01, b_min: initial}\n"
        "timing: {duration_s: 60}\nkinematic: {model: unicycle, integrator: robotarium}\n")
    return path


def step_times(main_py, iterations):
    """CPU time of each controller_step call (s) and of each whole iteration, in rps."""
    module = check.load_module(main_py)
    calls = []
    original = module.controller_step

    def timed(*args):
        start = time.process_time()
        out = original(*args)
        calls.append(time.process_time() - start)
        return out

    module.controller_step = timed
    # run_in_rps loads its own module: give it ours by patching the loader.
    loader = check.load_module
    check.load_module = lambda path: module
    try:
        _, _, _, per_iteration = check.run_in_rps(main_py, iterations)
    finally:
        check.load_module = loader
    return calls, per_iteration


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--iterations", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    why = check.rps_available()
    work = pathlib.Path(tempfile.mkdtemp(prefix="hybridnav-export-bench-"))
    walls = []
    for _ in range(args.repeats):
        start = time.perf_counter()
        check.export(SOURCE_DIR / "scenarios" / "paper" / "experiment3.yaml", work / "e3")
        walls.append(time.perf_counter() - start)
    print(json.dumps({"what": "hybridnav export robotarium experiment3.yaml (wall, whole command)",
                      "median_s": round(statistics.median(walls), 4), "max_s": round(max(walls), 4)}))
    if why:
        print(json.dumps({"skipped": why}))
        return 0
    cases = [("experiment3 (N = 3)", SOURCE_DIR / "scenarios" / "paper" / "experiment3.yaml"),
             ("ellipse20 (N = 20, product barrier)", twenty_robots(work / "ellipse20.yaml"))]
    for name, scenario in cases:
        main_py = check.export(scenario, work / scenario.stem)
        best = None
        for _ in range(args.repeats):
            calls, per_iteration = step_times(main_py, args.iterations)
            calls.sort()
            figures = (statistics.median(calls), calls[int(0.99 * (len(calls) - 1))], max(calls), per_iteration)
            best = figures if best is None or figures[0] < best[0] else best
        print(json.dumps({"what": f"exported controller step in rps, {name}", "iterations": args.iterations,
                          "median_ms": round(1e3 * best[0], 3), "p99_ms": round(1e3 * best[1], 3),
                          "max_ms": round(1e3 * best[2], 3), "whole_iteration_ms": round(1e3 * best[3], 3),
                          "share_of_33ms": round(best[0] / 0.033, 4),
                          "load_average": round(os.getloadavg()[0], 1)}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
