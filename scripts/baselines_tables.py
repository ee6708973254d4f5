#!/usr/bin/env python3
"""Compact tables of the controller comparison (docs/baselines.md) from merged campaign folders.

Usage: scripts/baselines_tables.py runs/baselines/NAME [...]   (written by scripts/baselines.sh)

One markdown table per campaign: a row per (controller, pose noise, friction) with the success
rate, runs with contacts and with barrier collisions, and medians over the completed runs of the
least pair distance, the time to converge (converged runs: every robot within
timing.convergence_tolerance_m of its target set for the hold time), the farthest robot's distance
to its target set at the end (mm), the final V, the saturation fraction,
the mean speed of the P's and the patrol rate (laps per minute, absolute, mean over the robots).
"""
import csv
import json
import statistics
import sys
from pathlib import Path


def median(values, fmt):
    values = [v for v in values if v is not None]
    return format(statistics.median(values), fmt) if values else "-"


def table(folder: Path) -> str:
    rows = list(csv.DictReader(open(folder / "campaign.csv", newline="")))
    groups = {}
    for r in rows:
        controller = r["controller.type"]
        pipeline = r.get("controller.barrier_certificate.pipeline", "hybridnav")
        if pipeline != "hybridnav":
            controller += f" ({pipeline})"
        key = (controller, float(r["noise.pose_sigma_m"]), float(r["ground.wheel_friction"]))
        summary = json.load(open(folder / "runs" / f"{int(r['run']):06d}" / "summary.json"))
        g = groups.setdefault(key, {"n": 0, "ok": 0, "contacts": 0, "coll": 0, "dist": [], "ttc": [], "far": [], "V": [],
                                    "sat": [], "speed": [], "laps": []})
        g["n"] += 1
        g["ok"] += r["success"] == "true"
        g["contacts"] += int(r["contacts_robot_robot"] or 0) + int(r["contacts_robot_obstacle"] or 0) > 0
        g["coll"] += int(r["collisions"] or 0) > 0
        if r["status"] != "ok":
            continue
        num = lambda k: float(r[k]) if r[k] else None
        g["dist"].append(num("min_pair_distance_m"))
        g["ttc"].append(num("time_to_converge_s"))
        g["V"].append(num("final_V"))
        far = num("final_target_distance_m") if r.get("final_target_distance_m") else None
        g["far"].append(far * 1000 if far is not None else None)
        g["sat"].append(num("saturation_fraction"))
        g["speed"].append(summary.get("mean_speed_mps"))
        lpm = summary.get("laps_per_minute") or []
        g["laps"].append(sum(abs(x) for x in lpm) / len(lpm) if lpm else None)
    order = {"hybrid": 0, "barrier_certificate": 1, "orca": 2}
    out = ["| controller | noise (cm) | friction | success | contacts | collisions | min pair dist. (m) |"
           " t converge (s) | farthest (mm) | final V | saturation | speed (m/s) | laps/min |",
           "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for (c, noise, mu), g in sorted(groups.items(), key=lambda kv: (order.get(kv[0][0], 9), kv[0][1], -kv[0][2])):
        out.append(f"| {c} | {noise * 100:g} | {mu:g} | {g['ok']}/{g['n']} | {g['contacts']} | {g['coll']} | "
                   f"{median(g['dist'], '.3f')} | {median(g['ttc'], '.1f')} | {median(g['far'], '.2g')} | {median(g['V'], '.1e')} | "
                   f"{median(g['sat'], '.3f')} | {median(g['speed'], '.3f')} | {median(g['laps'], '.2f')} |")
    return "\n".join(out)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for arg in sys.argv[1:]:
        folder = Path(arg)
        if not (folder / "campaign.csv").exists():
            sys.exit(f"{folder}: no campaign.csv (run scripts/baselines.sh first)")
        print(f"### {folder.name}\n\n{table(folder)}\n")
