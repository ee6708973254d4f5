#!/usr/bin/env python3
"""Tables of the robustness campaign (scripts/robustness.sh): one per experiment, one row per
factor level, from runs/robustness/EXPERIMENT/*/campaign.csv and the runs' summary.json.

    scripts/robustness_tables.py [runs/robustness/EXPERIMENT ...]   (default: all three)

Columns: successes (the campaign's criterion: converged, i.e. every robot within
timing.convergence_tolerance_m of its target set for the hold time, no barrier collision, no contact), runs
whose true positions crossed a barrier factor's zero, runs with a physical contact, the least pair distance (median, min),
the farthest robot's distance to its target set at the end (median, mm), final V (median), time to converge
(median of the converged runs), patrol rate (laps per minute, median over runs of the robots'
mean; patrols only), realized slip ratio (mean over runs of the robots' mean, max over all).
"""
import csv
import json
import re
import statistics
import sys
from pathlib import Path

# (folder, swept key, label, unit formatter) in table order; the nominal row comes from noise=0.
AXES = [
    ("noise", "noise.pose_sigma_m", "pose noise", lambda v: f"{float(v) * 1000:g} mm"),
    ("stiffness", "ground.slip_stiffness_N_per_mps", "slip stiffness", lambda v: f"{v} N/(m/s)"),
    ("friction", "ground.wheel_friction", "wheel friction", lambda v: v),
    ("calibration-0.02", None, "calibration sigma", lambda v: "2 %"),
    ("calibration-0.05", None, "calibration sigma", lambda v: "5 %"),
    ("calibration-0.1", None, "calibration sigma", lambda v: "10 %"),
    ("push", "noise.push_impulse_Ns", "pushes (0.05/s)", lambda v: f"{v} N s"),
]


def fmt(x, spec=".3g"):
    return "-" if x is None else format(x, spec)


def patrols_in(scenario: Path) -> bool:
    """Whether some robot of the campaign's scenario (as hybridnav writes it) moves along a curve:
    a patrol entry with a single polynomial (two make a point target) or a formation."""
    text = scenario.read_text()
    entries = re.findall(r"polynomials: \[([^\]]*)\]", text.split("\nformation:")[0])
    curves = any(len(re.findall(r'"[^"]*"', e)) == 1 for e in entries)
    formation = re.search(r"^formation:\s*\n\s+-", text, re.M) is not None
    return curves or formation


def cell_rows(folder: Path, key):
    with open(folder / "campaign.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    cells = {}
    for r in rows:
        level = r[key] if key else ""
        summary = folder / "runs" / r["run_folder"] / "summary.json"
        s = json.loads(summary.read_text()) if summary.exists() else {}
        cells.setdefault(level, []).append((r, s))
    return cells


def row(label, level, runs, patrols):
    ok = [r for r, _ in runs if r["status"] == "ok"]
    n = len(runs)
    succ = sum(r["success"] == "true" for r, _ in runs)
    contact = sum(int(r["contacts_robot_robot"] or 0) + int(r["contacts_robot_obstacle"] or 0) > 0 for r in ok)
    crossed = sum(int(r["collisions"] or 0) > 0 for r in ok)
    dist = [float(r["min_pair_distance_m"]) for r in ok if r["min_pair_distance_m"]]
    V = [float(r["final_V"]) for r in ok if r["final_V"]]
    far = [float(r["final_target_distance_m"]) * 1000 for r in ok if r.get("final_target_distance_m")]
    ttc = [float(r["time_to_converge_s"]) for r in ok if r["time_to_converge_s"]]
    rate, slip_mean, slip_max = [], [], 0.0
    for _, s in runs:
        lpm = s.get("laps_per_minute") or []
        if lpm and patrols:
            rate.append(statistics.mean(abs(x) for x in lpm))
        slip = (s.get("robustness") or {}).get("slip") or []
        if slip:
            slip_mean.append(statistics.mean(w["slip_ratio_mean"] for w in slip))
            slip_max = max(slip_max, max(w["slip_ratio_max"] for w in slip))
    med = lambda xs: statistics.median(xs) if xs else None
    return (f"| {label} | {level} | {succ}/{n} | {crossed} | {contact} | {fmt(med(dist))} m ({fmt(min(dist) if dist else None)}) "
            f"| {fmt(med(far), '.2g')} mm | {fmt(med(V), '.2g')} | {fmt(med(ttc), '.0f') + ' s' if ttc else '-'} | {fmt(med(rate), '.2f')} "
            f"| {fmt(statistics.mean(slip_mean) * 100 if slip_mean else None, '.2f')} % / {slip_max * 100:.0f} % |")


def table(folder: Path) -> str:
    lines = ["| factor | level | success | runs with a barrier crossing | runs with contact | min pair distance, median (min) "
             "| farthest from target at the end, median | final V, median "
             "| time to converge, median | patrol rate, laps/min | slip ratio, mean / max |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for sub, key, label, unit in AXES:
        path = folder / sub
        if not (path / "campaign.csv").exists():
            continue
        patrols = patrols_in(path / "scenario.yaml")
        for level, runs in cell_rows(path, key).items():
            name = "nominal" if sub == "noise" and float(level) == 0 else label
            lines.append(row(name, unit(level) if level or not key else level, runs, patrols))
    return "\n".join(lines)


def main():
    folders = [Path(a) for a in sys.argv[1:]] or [Path("runs/robustness") / n for n in ("experiment1", "experiment2", "experiment3")]
    for folder in folders:
        if not folder.is_dir():
            sys.exit(f"{folder}: no such campaign (run scripts/robustness.sh first)")
        print(f"### {folder.name}\n\n{table(folder)}\n")


if __name__ == "__main__":
    main()
