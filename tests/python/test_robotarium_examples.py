"""rps's own example scripts on hybridnav.robotarium, unchanged but for their import line, against
rps itself (docs/robotarium.md). Each script runs in a subprocess through robotarium_runner.py,
cut short after STEPS steps past the initialization drive (the drive itself runs whole), with
Python's and numpy's generators seeded alike.

- mode="robotarium": the poses after every step, the drive included, equal rps's within 1e-9 m
  (1e-6 m for the scripts that solve a QP), and so do the counted checks.
- mode="physics" and "kinematic": the script finishes; where rps counts no hard error (robots too
  close, outside the arena) none is counted here, or the test names the check that fired.

rps is taken from ../shared/robotarium_python_simulator (HYBRIDNAV_RPS_DIR overrides); without it,
or without cvxopt and matplotlib, the tests are skipped with the reason.
"""

import concurrent.futures
import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from conftest import SOURCE_DIR

RPS_DIR = pathlib.Path(os.environ.get("HYBRIDNAV_RPS_DIR", SOURCE_DIR.parent / "shared" / "robotarium_python_simulator"))
if not (RPS_DIR / "rps" / "robotarium.py").exists():
    pytest.skip(f"rps not found at {RPS_DIR} (set HYBRIDNAV_RPS_DIR): the Robotarium comparisons are skipped",
                allow_module_level=True)
for _module in ("cvxopt", "matplotlib"):
    try:
        __import__(_module)
    except ImportError:
        pytest.skip(f"python3-{_module} is missing (scripts/install-deps.sh): rps cannot run its examples",
                    allow_module_level=True)

RUNNER = pathlib.Path(__file__).resolve().parent / "robotarium_runner.py"
STEPS = 40
# Every script of rps/examples that needs no figure window (the plotting/ folder draws); True: it
# solves a QP.
SCRIPTS = {
    "go_to_goal": ("go_to_goal/go_to_point_si.py", True),
    "consensus": ("consensus/consensus.py", False),
    "formation_control": ("formation_control/formation_control.py", True),
    "leader_follower": ("leader_follower/leader_follower.py", True),
    "barrier_certificates": ("barrier_certificates/si_barriers.py", True),
    "sensors": ("sensors/sensor_readings.py", False),
    "state_estimation": ("state_estimation/dead_reckoning/dead_reckoning.py", True),
    "data_saving": ("data_saving/leader_follower_save_data.py", True),
    # The other scripts of those folders.
    "go_to_point_uni": ("go_to_goal/go_to_point_uni.py", True),
    "go_to_pose_clf": ("go_to_goal/go_to_pose_clf.py", True),
    "go_to_pose_hybrid": ("go_to_goal/go_to_pose_hybrid.py", True),
    "consensus_fewer_errors": ("consensus/consensus_fewer_errors.py", True),
    "uni_barriers": ("barrier_certificates/uni_barriers.py", True),
    "distance_sensor_avoidance": ("sensors/distance_sensor_avoidance.py", True),
    "ekf_experiment": ("state_estimation/extended_kalman_filter/ekf_experiment.py", True),
}
HARD = ("robots_too_close", "robots_outside_boundaries")
# Every script by default (about 190 s of CPU, 100 s of wall time in the thread pool: each run
# drives its robots onto the arena first, 400-1500 steps of rps's QP);
# HYBRIDNAV_ROBOTARIUM_EXAMPLES=quick runs three of them (about 25 s of CPU) while iterating.
if os.environ.get("HYBRIDNAV_ROBOTARIUM_EXAMPLES", "") == "quick":
    SCRIPTS = {k: SCRIPTS[k] for k in ("go_to_goal", "leader_follower", "sensors")}


def _run(name, impl, mode, workdir):
    script = RPS_DIR / "rps" / "examples" / SCRIPTS[name][0]
    out = workdir / f"{name}-{impl}-{mode}" / "poses.npz"
    out.parent.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONDONTWRITEBYTECODE="1")
    cmd = [sys.executable, str(RUNNER), "--impl", impl, "--mode", mode, "--script", str(script), "--steps",
           str(STEPS), "--out", str(out), "--rps-dir", str(RPS_DIR)]
    p = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        return {"error": f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}"}
    data = np.load(out)
    return {"poses": data["poses"], "initializing": data["initializing"], "errors": json.loads(str(data["errors"])),
            "stdout": p.stdout}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Every run, two at a time: {(name, impl, mode): result}."""
    workdir = tmp_path_factory.mktemp("robotarium")
    jobs = [(name, "rps", "rps") for name in SCRIPTS]
    jobs += [(name, "hybridnav", mode) for name in SCRIPTS for mode in ("robotarium", "physics", "kinematic")]
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        futures = {job: pool.submit(_run, *job, workdir) for job in jobs}
        return {job: f.result() for job, f in futures.items()}


def _ok(result):
    assert "error" not in result, result.get("error")
    return result


@pytest.mark.parametrize("name", SCRIPTS)
def test_robotarium_mode_reproduces_rps(runs, name):
    ref = _ok(runs[(name, "rps", "rps")])
    got = _ok(runs[(name, "hybridnav", "robotarium")])
    assert got["poses"].shape == ref["poses"].shape, "a different number of steps (the initialization drive differs)"
    assert np.array_equal(got["initializing"], ref["initializing"])
    assert (~ref["initializing"]).sum() == STEPS
    tolerance = 1e-6 if SCRIPTS[name][1] else 1e-9
    worst = np.max(np.abs(got["poses"][:, :2, :] - ref["poses"][:, :2, :]))
    print(f"{name}: robotarium mode {worst:.3g} m from rps over {len(ref['poses'])} steps")
    assert worst <= tolerance, f"{name}: poses {worst:.3g} m from rps's"
    heading = np.max(np.abs(np.angle(np.exp(1j * (got["poses"][:, 2, :] - ref["poses"][:, 2, :])))))
    assert heading <= tolerance
    assert got["errors"] == ref["errors"]


@pytest.mark.parametrize("mode", ["physics", "kinematic"])
@pytest.mark.parametrize("name", SCRIPTS)
def test_script_runs_in_hybridnav_modes(runs, name, mode):
    ref = _ok(runs[(name, "rps", "rps")])
    got = _ok(runs[(name, "hybridnav", mode)])
    assert (~got["initializing"]).sum() == STEPS
    assert np.all(np.isfinite(got["poses"]))
    b = np.array([-1.6, 1.6, -1.0, 1.0])
    x = got["poses"][~got["initializing"]]
    assert np.all((x[:, 0] > b[0] - 0.05) & (x[:, 0] < b[1] + 0.05) & (x[:, 1] > b[2] - 0.05) & (x[:, 1] < b[3] + 0.05))
    fired = {k: v for k, v in got["errors"].items() if k in HARD and not ref["errors"].get(k)}
    assert not fired, f"{name} in {mode} mode: {fired} where rps counts none (rps: {ref['errors']})"
    assert "Your simulation took approximately" in got["stdout"]  # debug()'s report
