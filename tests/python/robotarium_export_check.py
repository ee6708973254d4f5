#!/usr/bin/env python3
"""The exported Robotarium script against hybridnav, side by side.

For a scenario: `hybridnav export robotarium` writes main.py; it runs in rps (the Robotarium's
simulator, MPLBACKEND=Agg, no real-time wait, no figure) for ITERATIONS iterations, from the
exported initial conditions (skip_initialization, so that both start at the same poses) or after
rps's initialization drive (--initialize: the submission as the Robotarium runs it, for the error
counts); `hybridnav run --mode kinematic` runs the same scenario with the Robotarium integration
(kinematic.model=unicycle, kinematic.integrator=robotarium) with a trajectory row every tick. The
check: at every iteration, rps's pose (the axle midpoint) moved lookahead_m ahead along its heading
is hybridnav's P within the tolerance, and k jumps at the same iterations; first_bit_difference is
the first iteration whose P or heading differs in any bit (None: none does). rps runs with numpy's
float64 sin/cos/arctan2 taken from glibc (GLIBC_ELEMENTARY_ENV below; --numpy-simd keeps numpy's
own).

    python3 tests/python/robotarium_export_check.py scenarios/paper/experiment2.yaml [--iterations 300]

Used by tests/python/test_robotarium_export.py (short cuts) and scripts/robotarium_export_equivalence.sh
(whole runs). Prints one JSON line per scenario.
"""
import argparse
import contextlib
import importlib.util
import io
import json
import math
import os
import pathlib
import platform
import subprocess
import sys
import tempfile
import time

import numpy as np

SOURCE_DIR = pathlib.Path(os.environ.get("HYBRIDNAV_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY = os.environ.get("HYBRIDNAV_BINARY", str(SOURCE_DIR / "build" / "hybridnav"))
RPS_DIR = pathlib.Path(os.environ.get("HYBRIDNAV_RPS_DIR", SOURCE_DIR.parent / "shared" / "robotarium_python_simulator"))
TIME_STEP = 0.033
# numpy (1.24, bookworm) computes float64 sin, cos, arctan2, exp and log with its own AVX-512 code
# (Intel's SVML) where the CPU has it: up to 3 ulp from glibc's, which hybridnav (std::) and the
# script (math.) use. rps's own step calls np.cos, np.sin and np.arctan2, so on such a CPU rps
# steps the same commands 1 ulp apart from hybridnav. Without that dispatch numpy calls glibc, as
# on a CPU without AVX-512, and the two step alike bit for bit. docs/robotarium.md shows both.
GLIBC_ELEMENTARY_ENV = {"NPY_DISABLE_CPU_FEATURES": "AVX512F AVX512_SKX"}


def numpy_elementary_functions():
    """"glibc" when numpy's float64 sin, cos and arctan2 give glibc's bits here (math.*), else
    "numpy SIMD" (its own vectorised code)."""
    x = np.linspace(-4.0, 4.0, 1001)
    same = (np.array_equal(np.sin(x), [math.sin(v) for v in x]) and np.array_equal(np.cos(x), [math.cos(v) for v in x])
            and np.array_equal(np.arctan2(x, x[::-1]), [math.atan2(a, b) for a, b in zip(x, x[::-1])]))
    return "glibc" if same else "numpy SIMD"


def rps_available():
    """None when rps can run here, else why not."""
    if not (RPS_DIR / "rps" / "robotarium.py").is_file():
        return f"the Robotarium simulator rps is not at {RPS_DIR} (set HYBRIDNAV_RPS_DIR)"
    for module in ("matplotlib", "cvxopt"):
        if importlib.util.find_spec(module) is None:
            return f"rps needs {module} (Debian python3-{module})"
    return None


def export(scenario, out_dir, sets=()):
    """hybridnav export robotarium: the path of main.py."""
    cmd = [BINARY, "export", "robotarium", str(scenario), "--out", str(out_dir), "--force", "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, timeout=120)
    return pathlib.Path(out_dir) / "main.py"


def load_module(main_py):
    """main.py as a module (its main() not run), with rps importable."""
    os.environ.setdefault("MPLBACKEND", "Agg")
    if str(RPS_DIR) not in sys.path:
        sys.path.insert(0, str(RPS_DIR))
    spec = importlib.util.spec_from_file_location("hybridnav_export_main", main_py)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def run_in_rps(main_py, iterations=None, initialize=False, quiet=True):
    """Runs main.py's main() in rps in its folder; returns (poses, log, errors, seconds per iteration).

    iterations cuts the run (None: the script's own count). Without initialize the robots start at
    the initial conditions (rps's skip_initialization)."""
    module = load_module(main_py)
    import rps.robotarium as robotarium

    if iterations is not None:
        module.ITERATIONS = iterations
    made = []
    original = robotarium.Robotarium

    class Checked(original):
        def __init__(self, **kwargs):
            kwargs.update(sim_in_real_time=False, show_figure=False, skip_initialization=not initialize)
            super().__init__(**kwargs)
            made.append(self)

    module.robotarium.Robotarium = Checked
    cwd = os.getcwd()
    os.chdir(pathlib.Path(main_py).parent)
    stdout = io.StringIO()
    try:
        with contextlib.redirect_stdout(stdout) if quiet else contextlib.nullcontext():
            start = time.process_time()
            module.main()
            cpu = time.process_time() - start
        poses = np.load(module.POSES_FILE)
        log = np.load(module.LOG_FILE)
    finally:
        os.chdir(cwd)
        module.robotarium.Robotarium = original
    return poses, log, dict(made[0]._errors), cpu / max(1, module.ITERATIONS)


def read_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = [line.rstrip("\n").split(",") for line in f]
    return header, rows


def hybridnav_run(scenario, out_dir, iterations, sets=()):
    """hybridnav run --mode kinematic with the Robotarium integration, a trajectory row every tick:
    (its rows (iterations + 1) x 3 x N of P and theta as written, each robot's lookahead (m), jump
    iterations, summary)."""
    cmd = [BINARY, "run", str(scenario), "--mode", "kinematic", "--out", str(out_dir), "--force", "--quiet",
           "--set", "kinematic.model=unicycle", "--set", "kinematic.integrator=robotarium",
           "--set", f"timing.duration_s={iterations * TIME_STEP!r}", "--set", f"timing.output_period_s={TIME_STEP!r}",
           "--set", "snapshots.times_s=[]"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=False, timeout=3600)
    header, rows = read_csv(pathlib.Path(out_dir) / "trajectory.csv")
    col = {c: i for i, c in enumerate(header)}
    lookahead = None
    samples = {}
    for r in rows:
        t, robot = float(r[col["t_s"]]), int(r[col["robot"]])
        samples.setdefault(round(t / TIME_STEP), {})[robot] = (float(r[col["x_m"]]), float(r[col["y_m"]]),
                                                               float(r[col["theta_rad"]]))
    ticks = sorted(samples)
    n = len(samples[ticks[0]])
    scenario_yaml = (pathlib.Path(out_dir) / "scenario.yaml").read_text()
    lookahead = lookaheads(scenario_yaml, n)
    points = np.full((ticks[-1] + 1, 3, n), np.nan)
    for tick in ticks:
        for robot, pose in samples[tick].items():
            points[tick, :, robot - 1] = pose
    jumps = []
    header, rows = read_csv(pathlib.Path(out_dir) / "events.csv")
    for r in rows:
        if r[1] == "jump":
            jumps.append(round(float(r[0]) / TIME_STEP))
    summary = json.loads((pathlib.Path(out_dir) / "summary.json").read_text())
    return points, lookahead, jumps, summary


def points_of(poses, lookahead):
    """rps's poses (axle midpoints) as hybridnav's trajectory rows (P, theta): P = axle + L e(theta),
    in the order of operations hybridnav's Robotarium integration uses, so that equal poses give
    equal bits."""
    points = np.array(poses, dtype=float)
    for k in range(points.shape[0]):
        for i in range(points.shape[2]):
            x, y, th = poses[k, :, i]
            points[k, 0, i] = x + lookahead[i] * math.cos(th)
            points[k, 1, i] = y + lookahead[i] * math.sin(th)
    return points


def lookaheads(scenario_yaml, n):
    """Each robot's lookahead_m from the resolved scenario.yaml of a run."""
    values = []
    for line in scenario_yaml.splitlines():
        if "lookahead_m:" in line:
            values.append(float(line.split("lookahead_m:")[1].split(",")[0].split("}")[0]))
    # robot_defaults comes first when it is written, then one per robot.
    return values[-n:]


def compare(scenario, iterations=None, sets=(), work=None, initialize=False):
    """Exports, runs both and compares: a dict of figures."""
    work = pathlib.Path(work or tempfile.mkdtemp(prefix="hybridnav-export-"))
    # A cut is exported with its own duration, as the run below is made: under tuning: auto the
    # parameters come from a check run of min(20 s, duration), so a cut is a scenario of its own.
    cut = (f"timing.duration_s={iterations * TIME_STEP!r}",) if iterations is not None else ()
    main_py = export(scenario, work / "export", tuple(sets) + cut)
    start = time.perf_counter()
    poses, log, errors, cpu_per_iteration = run_in_rps(main_py, iterations, initialize=initialize)
    rps_wall = time.perf_counter() - start
    count = log.shape[0]
    rps_jumps = [i for i in range(count) if log[i, 1] == 1.0]
    result = {"scenario": str(scenario), "sets": list(sets), "iterations": count, "rps_errors": errors,
              "rps_jumps": len(rps_jumps), "rps_wall_s": round(rps_wall, 2),
              "step_cpu_ms": round(1e3 * cpu_per_iteration, 3)}
    if initialize:
        return result
    hn_points, lookahead, hn_jumps, summary = hybridnav_run(scenario, work / "run", count, sets)
    m = min(hn_points.shape[0], poses.shape[0])
    mine, theirs = points_of(poses[:m], lookahead), hn_points[:m]
    gap = np.hypot(theirs[:, 0, :] - mine[:, 0, :], theirs[:, 1, :] - mine[:, 1, :])
    differs = np.flatnonzero((mine != theirs).any(axis=(1, 2)))
    result.update(max_deviation_m=float(np.nanmax(gap)), compared_iterations=int(m),
                  first_bit_difference=int(differs[0]) if differs.size else None,
                  hybridnav_jumps=len(hn_jumps), same_jumps=hn_jumps == rps_jumps,
                  first_jump_difference=next((a for a, b in zip(hn_jumps + [None], rps_jumps + [None]) if a != b), None),
                  hybridnav_status=summary.get("status"), numpy_elementary_functions=numpy_elementary_functions())
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scenarios", nargs="+")
    parser.add_argument("--iterations", type=int, default=None, help="cut each run (default: the whole duration)")
    parser.add_argument("--set", action="append", default=[], help="a scenario override for both (repeatable)")
    parser.add_argument("--initialize", action="store_true",
                        help="rps's initialization drive first (as the Robotarium runs it); only rps's error counts")
    parser.add_argument("--tolerance", type=float, default=1e-6)
    parser.add_argument("--numpy-simd", action="store_true",
                        help="keep numpy's own AVX-512 sin/cos/arctan2 in rps (default: glibc's, see GLIBC_ELEMENTARY_ENV)")
    args = parser.parse_args()
    env = {k: v for k, v in os.environ.items() if k not in GLIBC_ELEMENTARY_ENV}
    env.update({} if args.numpy_simd else GLIBC_ELEMENTARY_ENV)
    if platform.machine() in ("x86_64", "AMD64") and env != dict(os.environ):
        # numpy reads the variable when it is imported: start over with (or without) it.
        os.execve(sys.executable, [sys.executable] + sys.argv, env)
    why = rps_available()
    if why:
        print("skipped: " + why)
        return 0
    failed = 0
    for s in args.scenarios:
        r = compare(s, args.iterations, args.set, initialize=args.initialize)
        # Equivalence is the poses and the jumps; rps's error counts (a property of the controller on
        # the scenario, e.g. ORCA's radius below rps's collision diameter) decide only with --initialize.
        # Where numpy's elementary functions are glibc's, rps steps as hybridnav does bit for bit.
        ok = not r["rps_errors"] if args.initialize else (
            r["max_deviation_m"] <= args.tolerance and r["same_jumps"]
            and (r["first_bit_difference"] is None or r["numpy_elementary_functions"] != "glibc"))
        failed += not ok
        print(json.dumps(r), flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
