#!/usr/bin/env python3
"""Tables of the estimation campaign (scripts/robustness.sh --estimation, docs/robustness.md):
per scenario and controller, without and with the pose filter and the online calibration, from
runs/robustness/estimation/SCENARIO/*/campaign.csv and the runs' timeseries.csv.

    scripts/robustness_estimation_tables.py [runs/robustness/estimation/SCENARIO ...]
                                            (default: every scenario folder there)

Success is judged twice, both by the verdict in metres (docs/outputs.md):
- at 5 mm: the run's own summary (`success`: converged with timing.convergence_tolerance_m's
  default 5 mm, no barrier crossing, no contact);
- at the scenario's reference tolerance: the smallest of 5, 10, 20 and 40 mm that the undisturbed
  run (the `nominal` cell: no noise, exact calibration, hybrid controller, no estimation) meets,
  recomputed from the runs' timeseries.csv (every robot within it at every row of the last 5 % of
  the run, the hold time of the verdict), with the same no-crossing and no-contact conditions.
  The layers can at best give the disturbed run back its undisturbed behaviour; where that
  behaviour itself misses 5 mm (Experiments 2 and 3), this is the tolerance that asks for it.
A level "breaks" a controller when under 80 % of its runs (8 of 10) succeed at the reference tolerance,
a barrier is crossed or a body touches. A folder AXIS+TAG (a part of a cell run separately,
HYBRIDNAV_TAG) is read with AXIS.
"""
import csv
import statistics
import sys
from pathlib import Path

ROOT = Path("runs/robustness/estimation")
CONTROLLERS = ["hybrid", "barrier_certificate", "orca"]
TOLERANCES = [0.005, 0.01, 0.02, 0.04]
HOLD = 0.05  # the verdict's hold time, a fraction of the run
CAL = ("0.02", "0.05", "0.1")
NOISE = ("0.01", "0.02", "0.04")
LEVELS = [("calibration", s, f"calibration-{s}", None, f"{float(s) * 100:g} %") for s in CAL] + [
    ("noise", s, "noise", "noise.pose_sigma_m", f"{float(s) * 1000:g} mm") for s in NOISE]
COMBOS = (("none", "none"), ("kalman", "none"), ("none", "online"), ("kalman", "online"))


def folders(scenario: Path, sub: str):
    return [p for p in sorted(scenario.glob(f"{sub}*")) if p.name == sub or p.name.startswith(sub + "+")]


def read(scenario: Path, sub: str):
    """The rows of cell `sub`: of its folder and its tagged folders (sub+TAG). Each controller's rows
    come from one folder only, the untagged one when it has that controller (a later full run)."""
    rows, taken = [], set()
    for folder in sorted(folders(scenario, sub), key=lambda p: p.name != sub):
        p = folder / "campaign.csv"
        if not p.exists():
            continue
        with open(p, newline="") as f:
            here = [dict(r, _folder=str(folder)) for r in csv.DictReader(f)]
        rows += [r for r in here if controller(r) not in taken]
        taken |= {controller(r) for r in here}
    return rows


def controller(r):
    return r.get("controller.type") or r.get("controller")


def timeseries(r):
    folder, run = Path(r["_folder"]), f"{int(r['run']):06d}"
    # A merged sharded cell keeps its runs in its shard folders (HYBRIDNAV_SHARD, HYBRIDNAV_MERGE).
    found = [p for p in [folder / "runs" / run / "timeseries.csv", *folder.glob(f"shard-*/runs/{run}/timeseries.csv")]
             if p.exists()]
    if "_series" not in r:
        rows = []
        if found:
            p = found[0]
            with open(p, newline="") as f:
                rows = list(csv.DictReader(f))
        r["_series"] = rows
    return r["_series"]


def column(r, name):
    return [float(x[name]) for x in timeseries(r) if x.get(name) not in (None, "")]


def held_distance(r):
    """The largest target distance over the last 5 % of the run (m), None without data."""
    rows = timeseries(r)
    if not rows or "target_distance_m" not in rows[0]:
        return None
    end = float(rows[-1]["t_s"])
    tail = [float(x["target_distance_m"]) for x in rows if float(x["t_s"]) >= (1.0 - HOLD) * end]
    return max(tail) if tail else None


def safe(r):
    return (r["status"] == "ok" and int(r["collisions"] or 0) == 0 and
            int(r["contacts_robot_robot"] or 0) + int(r["contacts_robot_obstacle"] or 0) == 0)


def succeeded(r, tol):
    d = held_distance(r)
    return safe(r) and d is not None and d <= tol


def reference_tolerance(scenario: Path):
    nominal = [r for r in read(scenario, "nominal") if controller(r) == "hybrid" and
               r.get("estimation.pose_filter", "none") == "none" and r.get("estimation.wheel_calibration", "none") == "none"]
    d = held_distance(nominal[0]) if nominal else None
    if d is None:
        return 0.005, None
    return next((t for t in TOLERANCES if d <= t), TOLERANCES[-1]), d


def stats(rows, tol):
    ok = [r for r in rows if r["status"] == "ok"]
    dist = [float(r["min_pair_distance_m"]) for r in ok if r.get("min_pair_distance_m")]
    held = [d for d in (held_distance(r) for r in ok) if d is not None]
    return {"n": len(rows), "succ5": sum(r["success"] == "true" for r in rows),
            "succ": sum(succeeded(r, tol) for r in rows),
            "crossed": sum(int(r["collisions"] or 0) > 0 for r in ok),
            "contact": sum(int(r["contacts_robot_robot"] or 0) + int(r["contacts_robot_obstacle"] or 0) > 0 for r in ok),
            "dist_min": min(dist) if dist else None, "dist_med": statistics.median(dist) if dist else None,
            "held": statistics.median(held) if held else None}


def broken(st):
    return st["n"] > 0 and (st["succ"] < 0.8 * st["n"] or st["crossed"] > 0 or st["contact"] > 0)


def mm(v):
    return "-" if v is None else f"{v * 1000:.1f} mm"


def cell(st):
    if not st or st["n"] == 0:
        return "-"
    d = "-" if st["dist_min"] is None else f"{st['dist_min']:.3f}"
    return f"{st['succ']}/{st['n']} ({st['succ5']}), {st['crossed']} crossed, min {d} m"


def select(rows, **kv):
    return [r for r in rows if all((controller(r) if k == "controller" else r.get(k)) == v for k, v in kv.items())]


def combo_rows(rows, c, pf, wc):
    return [r for r in select(rows, controller=c) if r.get("estimation.pose_filter", "none") == pf and
            r.get("estimation.wheel_calibration", "none") == wc]


def target_table(target, tol, intro):
    out = []
    if not target:
        return out
    out += [f"{intro} (success at the reference tolerance and at 5 mm; runs "
            "with a barrier crossing; least pair distance, min (median); the largest target distance over the last "
            "5 %, median; the filter's error and the raw measurement's, mean over the run of the largest robot's; "
            "the calibration's largest relative error at the end, median):", "",
            "| controller | pose filter | calibration | success | at 5 mm | crossed | min pair (median) | target distance | "
            "filter error | measurement error | calibration error |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for c in CONTROLLERS:
        for pf, wc in COMBOS:
            rows = combo_rows(target, c, pf, wc)
            if not rows:
                continue
            st = stats(rows, tol)
            fe, me, ce = [], [], []
            for r in rows:
                f, m, k = column(r, "filter_error_max_m"), column(r, "measurement_error_max_m"), column(r, "calibration_error_max")
                if f:
                    fe.append(statistics.mean(f))
                    me.append(statistics.mean(m))
                if k:
                    ce.append(k[-1])
            avg = lambda xs: mm(statistics.mean(xs)) if xs else "-"
            dm = "-" if st["dist_min"] is None else f"{st['dist_min']:.3f} ({st['dist_med']:.3f}) m"
            out.append(f"| {c} | {pf} | {wc} | {st['succ']}/{st['n']} | {st['succ5']}/{st['n']} | {st['crossed']} | "
                       f"{dm} | {mm(st['held'])} | {avg(fe)} | {avg(me)} | "
                       f"{(f'{statistics.median(ce) * 100:.2f} %') if ce else '-'} |")
    out.append("")
    return out


def scenario_tables(scenario: Path):
    tol, nominal_d = reference_tolerance(scenario)
    out = [f"#### {scenario.name}", ""]
    if nominal_d is None:
        held = "no nominal run: 5 mm assumed"
    elif nominal_d > TOLERANCES[-1]:
        held = f"the undisturbed hybrid run holds only {mm(nominal_d)} over its last 5 %, beyond every tolerance"
    else:
        held = f"the undisturbed hybrid run holds {mm(nominal_d)} over its last 5 %"
    out.append(f"Reference tolerance {tol * 1000:g} mm ({held}). "
               "Success is given as `at the reference tolerance/runs (at 5 mm)`.")
    out.append("")
    nominal = read(scenario, "nominal")
    if nominal:
        out += ["Undisturbed (no noise, exact calibration), one run each: the largest target distance over the last 5 %, "
                "and the least pair distance:", "", "| controller | none | kalman | online | kalman + online |",
                "|---|---|---|---|---|"]
        for c in CONTROLLERS:
            cells = []
            for pf, wc in COMBOS:
                rows = combo_rows(nominal, c, pf, wc)
                st = stats(rows, tol) if rows else None
                cells.append("-" if not st else f"{mm(st['held'])}, {st['dist_min']:.3f} m")
            if any(x != "-" for x in cells):
                out.append(f"| {c} | " + " | ".join(cells) + " |")
        out.append("")
    for sub, intro in (("target", "Calibration sigma 5 % and pose noise 10 mm at once"),
                       ("long", "The same cell run long enough for the undisturbed run to meet 5 mm (the `long` axis)")):
        out += target_table(read(scenario, sub), tol, intro)
    header = "| factor | level | " + " | ".join(f"{c} without | {c} with" for c in CONTROLLERS) + " |"
    lines, first, seen = [], {}, set()
    for axis, value, sub, key, label in LEVELS:
        cells = []
        for c in CONTROLLERS:
            for w in ("without", "with"):
                rows = read(scenario, f"{sub}-{w}")
                if key:
                    rows = [r for r in rows if r.get(key) == value]
                rows = select(rows, controller=c)
                st = stats(rows, tol) if rows else None
                cells.append(cell(st))
                if st:
                    seen.add((c, w, axis))
                if st and broken(st) and (c, w, axis) not in first:
                    first[(c, w, axis)] = label
        if any(x != "-" for x in cells):
            lines.append(f"| {axis} | {label} | " + " | ".join(cells) + " |")
    grid = []
    for s in CAL:
        for w in ("without", "with"):
            rows = read(scenario, f"grid-{s}-{w}")
            for c in CONTROLLERS:
                for v in NOISE:
                    sel = [r for r in select(rows, controller=c) if r.get("noise.pose_sigma_m") == v]
                    if sel:
                        grid.append((c, w, s, v, stats(sel, tol)))
    if lines:
        out += ["One factor at a time, without and with both layers:", "", header,
                "|---|---|" + "---|" * (2 * len(CONTROLLERS)), *lines, ""]
        out += ["First breaking level (under 80 % of the runs succeed at the reference tolerance, a crossing or a contact; "
                "'not broken': not at the highest level run; 'not run': no data):", "",
                "| factor | " + " | ".join(f"{c} without | {c} with" for c in CONTROLLERS) + " |",
                "|---|" + "---|" * (2 * len(CONTROLLERS))]
        for axis in ("calibration", "noise"):
            out.append(f"| {axis} | " + " | ".join(
                first.get((c, w, axis), "not broken" if (c, w, axis) in seen else "not run")
                for c in CONTROLLERS for w in ("without", "with")) + " |")
        out.append("")
    if grid:
        out += ["Both at once (the 3 x 3 grid):", "", "| controller | layers | calibration | 10 mm | 20 mm | 40 mm |",
                "|---|---|---|---|---|---|"]
        for c in CONTROLLERS:
            for w in ("without", "with"):
                for s in CAL:
                    cells = [next((cell(st) for (c2, w2, s2, v2, st) in grid if (c2, w2, s2, v2) == (c, w, s, v)), "-")
                             for v in NOISE]
                    if any(x != "-" for x in cells):
                        out.append(f"| {c} | {w} | {float(s) * 100:g} % | " + " | ".join(cells) + " |")
        out.append("")
    return out


def main():
    scenarios = [Path(a) for a in sys.argv[1:]] or sorted(p for p in ROOT.iterdir() if p.is_dir())
    for s in scenarios:
        print("\n".join(scenario_tables(s)))


if __name__ == "__main__":
    main()
