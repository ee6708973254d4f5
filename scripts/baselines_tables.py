#!/usr/bin/env python3
"""Compact tables of the controller comparison (docs/baselines.md) from merged campaign folders.

Usage: scripts/baselines_tables.py runs/baselines/NAME [...]   (written by scripts/baselines.sh)

One markdown table per campaign: a row per (controller, pose noise, friction) with the success
rate, runs with contacts and with barrier collisions, and medians over the completed runs of the
least pair distance, the time to converge (converged runs: every robot within
timing.convergence_tolerance_m of its target set for the hold time), the farthest robot's distance
to its target set at the end (mm), the final V, the saturation fraction,
the mean speed of the P's and the patrol rate (laps per minute, absolute, mean over the robots).
Every figure is a column of the campaign's cells.csv (written by hybridnav merge): nothing is
recomputed from the runs.
"""
import csv
import sys
from pathlib import Path


def median(row, metric, fmt, scale=1.0):
    """The cell's median of metric as cells.csv holds it (empty: no value), formatted."""
    v = row.get(f"{metric}_median", "")
    return format(float(v) * scale, fmt) if v != "" else "-"


def table(folder: Path) -> str:
    with open(folder / "cells.csv", newline="") as f:
        cells = list(csv.DictReader(f))
    rows = []
    for r in cells:
        controller = r["controller.type"]
        pipeline = r.get("controller.barrier_certificate.pipeline", "hybridnav")
        if pipeline != "hybridnav":
            controller += f" ({pipeline})"
        rows.append(((controller, float(r["noise.pose_sigma_m"]), float(r["ground.wheel_friction"])), r))
    order = {"hybrid": 0, "barrier_certificate": 1, "orca": 2}
    out = ["| controller | noise (cm) | friction | success | contacts | collisions | min pair dist. (m) |"
           " t converge (s) | farthest (mm) | final V | saturation | speed (m/s) | laps/min |",
           "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for (c, noise, mu), r in sorted(rows, key=lambda kv: (order.get(kv[0][0], 9), kv[0][1], -kv[0][2])):
        out.append(f"| {c} | {noise * 100:g} | {mu:g} | {r['successes']}/{r['runs']} | {r['runs_with_contacts']} | "
                   f"{r['runs_with_collisions']} | {median(r, 'min_pair_distance_m', '.3f')} | "
                   f"{median(r, 'time_to_converge_s', '.1f')} | {median(r, 'final_target_distance_m', '.2g', 1000)} | "
                   f"{median(r, 'final_V', '.1e')} | {median(r, 'saturation_fraction', '.3f')} | "
                   f"{median(r, 'mean_speed_mps', '.3f')} | {median(r, 'patrol_rate_lpm', '.2f')} |")
    return "\n".join(out)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for arg in sys.argv[1:]:
        folder = Path(arg)
        if not (folder / "cells.csv").exists():
            sys.exit(f"{folder}: no cells.csv (run scripts/baselines.sh first, or hybridnav merge {folder})")
        print(f"### {folder.name}\n\n{table(folder)}\n")
