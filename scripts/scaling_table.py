#!/usr/bin/env python3
"""The tables of docs/scaling.md from the runs of scripts/scaling.sh.

Usage: scripts/scaling_table.py [runs/scaling]

One markdown table per mode (kinematic, physics): a row per (scenario, controller) with the
collisions (barrier-factor sign changes of the true positions), the physics contacts (robot-robot
+ robot-obstacle), the least distance between two P's, the time after which every robot stayed within
timing.convergence_tolerance_m of its target set ("no" with the farthest robot's distance at the
end and the final V), the patrol rate (mean |laps per minute| about the
origin), the jumps (with Xi empty), the barrier the tuning chose (local rows) and the real-time
factor. A run that is missing or failed says so.
"""
import json
import sys
from pathlib import Path

SCENARIOS = ["circle10", "circle20", "circle50", "circle100", "swap4", "swap10", "swap20", "swap50", "formation10", "two_rings30"]
CONTROLLERS = ["local", "product", "bc", "orca"]


def row(folder: Path, scenario: str, controller: str) -> str:
    summary = folder / "summary.json"
    if not summary.is_file():
        what = "no summary (failed or unfinished)" if folder.with_suffix(".log").is_file() else "not run"
        return f"| {scenario} | {controller} | {what} | | | | | | | | |"
    s = json.load(open(summary))
    contacts = "-"
    if s.get("mode") == "physics":
        contacts = str(int(s.get("contacts_robot_robot") or 0) + int(s.get("contacts_robot_obstacle") or 0))
    ttc = s.get("time_to_converge_s")
    far = s.get("final_target_distance_m")
    far = f"{far * 1000:.2g} mm off, " if far is not None else ""
    converged = f"{ttc:.1f}" if ttc is not None else f"no ({far}V={s.get('final_V', float('nan')):.2g})"
    lpm = s.get("laps_per_minute") or []
    laps = f"{sum(abs(x) for x in lpm) / len(lpm):.2f}" if lpm else "-"
    jumps = s.get("jumps") or []
    xi_empty = sum(1 for j in jumps if j.get("xi_empty"))
    barrier = "-"
    if controller == "local":
        log = folder.with_suffix(".log")  # the run's stderr: the tuning's reasons
        text = log.read_text() if log.is_file() else ""
        barrier = "per group" if "barrier: b per robot group" in text else "team"
    dist = s.get("min_pair_distance_m")
    dist = f"{dist:.3f}" if dist is not None else "-"
    return (f"| {scenario} | {controller} | {s.get('status', '?')} | {s.get('collisions', '-')} | {contacts} | {dist} | "
            f"{converged} | {laps} | {s.get('jump_count', len(jumps))} ({xi_empty}) | {barrier} | "
            f"{s.get('real_time_factor', float('nan')):.1f} |")


def main() -> None:
    root = Path(sys.argv[1] if len(sys.argv) > 1 else "runs/scaling")
    for mode in ["kinematic", "physics"]:
        if not (root / mode).is_dir():
            continue
        print(f"### {mode.capitalize()}\n")
        print("| scenario | controller | status | collisions | contacts | min pair distance (m) | converged after (s) |"
              " patrol (laps/min) | jumps (Xi empty) | b | real-time factor |")
        print("|---|---|---|---|---|---|---|---|---|---|---|")
        for scenario in SCENARIOS:
            for controller in CONTROLLERS:
                folder = root / mode / scenario / controller
                if folder.exists() or folder.with_suffix(".log").exists():
                    print(row(folder, scenario, controller))
        print()


if __name__ == "__main__":
    main()
