#!/usr/bin/env python3
"""Tables of the estimation campaign (scripts/robustness.sh --estimation, docs/robustness.md):
per experiment and controller, without and with the pose filter and the online calibration, from
runs/robustness/estimation/EXPERIMENT/*/campaign.csv and the runs' timeseries.csv.

    scripts/robustness_estimation_tables.py [runs/robustness/estimation/EXPERIMENT ...]
                                            (default: every experiment folder there)

A level "breaks" a controller when fewer than 8 of its runs succeed (the campaign's criterion:
converged, no barrier crossing, no contact), a barrier is crossed or a body touches.
"""
import csv
import statistics
import sys
from pathlib import Path

ROOT = Path("runs/robustness/estimation")
CONTROLLERS = ["hybrid", "barrier_certificate", "orca"]
LEVELS = [("calibration", s, f"calibration-{s}", None, f"{float(s) * 100:g} %") for s in ("0.02", "0.05", "0.1")] + [
    ("noise", s, "noise", "noise.pose_sigma_m", f"{float(s) * 1000:g} mm") for s in ("0.01", "0.02", "0.04")]


def read(folder: Path):
    p = folder / "campaign.csv"
    if not p.exists():
        return []
    with open(p, newline="") as f:
        return list(csv.DictReader(f))


def series(folder: Path, run: str, column: str):
    p = folder / "runs" / f"{int(run):06d}" / "timeseries.csv"
    if not p.exists():
        return []
    with open(p, newline="") as f:
        rows = list(csv.DictReader(f))
    return [float(r[column]) for r in rows if column in r and r[column] != ""]


def stats(rows):
    ok = [r for r in rows if r["status"] == "ok"]
    n = len(rows)
    succ = sum(r["success"] == "true" for r in rows)
    crossed = sum(int(r["collisions"] or 0) > 0 for r in ok)
    contact = sum(int(r["contacts_robot_robot"] or 0) + int(r["contacts_robot_obstacle"] or 0) > 0 for r in ok)
    dist = [float(r["min_pair_distance_m"]) for r in ok if r.get("min_pair_distance_m")]
    V = [float(r["final_V"]) for r in ok if r.get("final_V")]
    return {"n": n, "succ": succ, "crossed": crossed, "contact": contact,
            "dist_min": min(dist) if dist else None, "dist_med": statistics.median(dist) if dist else None,
            "V": statistics.median(V) if V else None}


def broken(st):
    return st["n"] > 0 and (st["succ"] < 0.8 * st["n"] or st["crossed"] > 0 or st["contact"] > 0)


def cell(st):
    if not st or st["n"] == 0:
        return "-"
    d = "-" if st["dist_min"] is None else f"{st['dist_min']:.3f}"
    return f"{st['succ']}/{st['n']}, {st['crossed']} crossed, min {d} m"


def select(rows, **kv):
    return [r for r in rows if all(r.get(k) == v for k, v in kv.items())]


def experiment_tables(folder: Path):
    name = folder.name
    out = [f"### {name}", ""]
    # The target cell: calibration 5 % and noise 10 mm, the four combinations.
    target = read(folder / "target")
    if target:
        out += ["Calibration sigma 5 % and pose noise 10 mm at once (success, runs with a barrier crossing, least pair "
                "distance; final V median; the filter's error and the raw measurement's, mean over the run of the "
                "largest robot's; the calibration's largest relative error at the end, median):", "",
                "| controller | pose filter | calibration | success | crossed | min pair (median) | final V | "
                "filter error | measurement error | calibration error |", "|---|---|---|---|---|---|---|---|---|---|"]
        for c in CONTROLLERS:
            for pf, wc in (("none", "none"), ("kalman", "none"), ("none", "online"), ("kalman", "online")):
                rows = select(target, **{"controller.type": c, "estimation.pose_filter": pf,
                                         "estimation.wheel_calibration": wc})
                if not rows:
                    continue
                st = stats(rows)
                fe, me, ce = [], [], []
                for r in rows:
                    f = series(folder / "target", r["run"], "filter_error_max_m")
                    m = series(folder / "target", r["run"], "measurement_error_max_m")
                    k = series(folder / "target", r["run"], "calibration_error_max")
                    if f:
                        fe.append(statistics.mean(f))
                        me.append(statistics.mean(m))
                    if k:
                        ce.append(k[-1])
                mm = lambda xs: f"{statistics.mean(xs) * 1000:.1f} mm" if xs else "-"
                out.append(f"| {c} | {pf} | {wc} | {st['succ']}/{st['n']} | {st['crossed']} | "
                           f"{st['dist_min']:.3f} ({st['dist_med']:.3f}) m | {st['V']:.2g} | {mm(fe)} | {mm(me)} | "
                           f"{(f'{statistics.median(ce) * 100:.2f} %') if ce else '-'} |")
        out.append("")
    # The axes, without and with.
    header = "| factor | level | " + " | ".join(f"{c} without | {c} with" for c in CONTROLLERS) + " |"
    lines = []
    first, seen = {}, set()
    for axis, value, sub, key, label in LEVELS:
        cells = []
        for c in CONTROLLERS:
            for w in ("without", "with"):
                rows = read(folder / f"{sub}-{w}")
                if key:
                    rows = [r for r in rows if r.get(key) == value]
                rows = select(rows, **{"controller.type": c})
                st = stats(rows) if rows else None
                cells.append(cell(st))
                if st:
                    seen.add((c, w, axis))
                if st and broken(st) and (c, w, axis) not in first:
                    first[(c, w, axis)] = label
        if any(x != "-" for x in cells):
            lines.append(f"| {axis} | {label} | " + " | ".join(cells) + " |")
    if lines:
        out += ["Success, runs with a barrier crossing and the least pair distance, without and with both layers:", "",
                header, "|---|---|" + "---|" * (2 * len(CONTROLLERS)), *lines, ""]
        out += ["First breaking level (fewer than 8/10 succeed, a crossing or a contact; 'not broken': not at "
                "the highest level run; 'not run': no data):", "", "| factor | " + " | ".join(f"{c} without | {c} with" for c in CONTROLLERS) + " |",
                "|---|" + "---|" * (2 * len(CONTROLLERS))]
        for axis in ("calibration", "noise"):
            out.append(f"| {axis} | " + " | ".join(
                first.get((c, w, axis), "not broken" if (c, w, axis) in seen else "not run")
                for c in CONTROLLERS for w in ("without", "with")) + " |")
        out.append("")
    return out


def main():
    folders = [Path(a) for a in sys.argv[1:]] or sorted(p for p in ROOT.iterdir() if p.is_dir())
    for f in folders:
        print("\n".join(experiment_tables(f)))


if __name__ == "__main__":
    main()
