#!/usr/bin/env python3
"""Example (a): run Experiment 2 of the paper in physics mode and plot V(t) and the pair distances.

    PYTHONPATH=build/python python3 examples/python/a_experiment2_plots.py --out /tmp/exp2.png

Writes one PNG with two panels: V(t) (log scale) from the run's series, and the distance of each
pair of points P from the trajectory (the run's logged samples).
"""
import argparse
import itertools
import pathlib

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hybridnav  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
DEFAULT_SCENARIO = HERE.parents[1] / "scenarios" / "paper" / "experiment2.yaml"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=str(DEFAULT_SCENARIO))
    parser.add_argument("--duration", type=float, default=None, help="simulated seconds (default: the scenario's)")
    parser.add_argument("--out", default="experiment2.png", help="the PNG to write")
    args = parser.parse_args()

    overrides = {}
    if args.duration is not None:
        overrides = {"timing.duration_s": str(args.duration), "snapshots.times_s": "[]"}
    scenario = hybridnav.load_scenario(args.scenario, overrides)
    result = hybridnav.run(scenario, mode="physics")
    if not result["ok"]:
        raise SystemExit(f"the run failed: {result['error']}")
    summary = result["summary"]

    # Trajectory rows are (t, robot) blocks: reshape each column to (samples, robots).
    traj = result["trajectory"]
    n = scenario.robot_count
    t = traj["t_s"].reshape(-1, n)[:, 0]
    x = traj["x_m"].reshape(-1, n)
    y = traj["y_m"].reshape(-1, n)

    fig, (ax_v, ax_d) = plt.subplots(2, 1, figsize=(8, 6), sharex=True, constrained_layout=True)
    series = result["series"]
    ax_v.semilogy(series["t_s"], series["target_distance_m"], color="tab:blue", label="farthest robot")
    ax_v.semilogy(series["t_s"], series["V"], color="tab:orange", linewidth=0.8, label="V = |p|^2")
    ax_v.axhline(summary["convergence_tolerance_m"], color="gray", linestyle="--", linewidth=1,
                 label="convergence tolerance (m)")
    ax_v.set_ylabel("distance to target (m); V")
    ax_v.set_title(f"{scenario.name}: physics, {summary['sim_time_s']:.1f} s, {summary['jump_count']} jumps")
    ax_v.legend(loc="upper right")
    for i, j in itertools.combinations(range(n), 2):
        ax_d.plot(t, np.hypot(x[:, i] - x[:, j], y[:, i] - y[:, j]), label=f"robots {i + 1}-{j + 1}")
    ax_d.set_xlabel("t (s)")
    ax_d.set_ylabel("pair distance (m)")
    ax_d.legend(loc="upper right")
    out = pathlib.Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=100)
    print(f"{out}: V from {series['V'][0]:.3g} to {series['V'][-1]:.3g}, "
          f"least pair distance {summary['min_pair_distance_m']:.3f} m")


if __name__ == "__main__":
    main()
