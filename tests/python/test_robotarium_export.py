"""`hybridnav export robotarium` and `hybridnav import robotarium` against rps (the Robotarium's
simulator) and `hybridnav run --mode kinematic` with the Robotarium integration.

Short cuts (90 iterations, 3 s) of every exportable case; scripts/robotarium_export_equivalence.sh
runs them whole. rps comes from ../shared/robotarium_python_simulator (HYBRIDNAV_RPS_DIR); without
it, cvxopt or matplotlib the rps tests are skipped with the reason.
"""
import json
import math
import os
import pathlib
import subprocess

import numpy as np
import pytest

import robotarium_export_check as check
from conftest import BINARY, SOURCE_DIR

CUT = 90
SHORT = 30  # the other controllers' cases: 1 s each
PAPER = SOURCE_DIR / "scenarios" / "paper"
BASELINES = SOURCE_DIR / "scenarios" / "baselines"
SCENARIOS = [PAPER / f"{s}.yaml" for s in ("example2", "example3", "experiment1", "experiment2", "experiment3")] + [
    BASELINES / f"{s}.yaml" for s in ("ellipse4", "formation_disc", "swap8", "swap4")]
# Each scenario with every controller type the export has, as the scenario writes it (swap8: tuning
# auto, so the local barrier and barrier_bounded scaling; swap4: the barrier certificates' robotarium
# pipeline), then the others (the barrier certificates with the pipeline the scenario gives: hybridnav
# unless written), and the other keys with an export of their own.
BY_TYPE = {"hybrid": ("controller.type=hybrid",), "barrier_certificate": ("controller.type=barrier_certificate",),
           "orca": ("controller.type=orca",)}
WRITTEN = {"swap4": "barrier_certificate"}  # the others are hybrid
CASES = [(s, "as written", (), CUT) for s in SCENARIOS] + [
    (s, kind, sets, SHORT) for s in SCENARIOS for kind, sets in BY_TYPE.items() if kind != WRITTEN.get(s.stem, "hybrid")] + [
    (PAPER / "experiment2.yaml", "local barrier", ("controller.barrier=local",), SHORT),
    (BASELINES / "ellipse4.yaml", "tuning auto: local barrier, patrol, barrier_bounded", ("controller.tuning=auto",), SHORT),
    (PAPER / "experiment3.yaml", "bc robotarium + obstacles",
     ("controller.type=barrier_certificate", "controller.barrier_certificate.pipeline=robotarium"), SHORT),
    (PAPER / "experiment2.yaml", "bc robotarium_unicycle + obstacles",
     ("controller.type=barrier_certificate", "controller.barrier_certificate.pipeline=robotarium_unicycle"), SHORT),
]


def read_csv(path):
    """The numeric columns of a CSV file as {column: float array} (text columns left out)."""
    header, rows = check.read_csv(path)
    out = {}
    for c, name in enumerate(header):
        try:
            out[name] = np.array([float(r[c]) for r in rows])
        except ValueError:
            pass
    return out


@pytest.fixture(scope="module")
def rps():
    why = check.rps_available()
    if why:
        pytest.skip(why)


@pytest.mark.parametrize("scenario,kind,sets,cut", CASES, ids=[f"{s.stem}-{k}" for s, k, _, _ in CASES])
def test_the_exported_script_in_rps_steps_as_hybridnav(rps, scenario, kind, sets, cut, tmp_path):
    r = check.compare(scenario, cut, sets=sets, work=tmp_path)
    assert r["compared_iterations"] == cut + 1
    assert r["max_deviation_m"] <= 1e-6, r
    if r["numpy_elementary_functions"] == "glibc":  # ctest runs rps so (robotarium_export_check.GLIBC_ELEMENTARY_ENV)
        assert r["first_bit_difference"] is None, r
    assert r["same_jumps"], r
    assert r["rps_errors"] == {}, r


def test_numpy_gives_glibcs_elementary_functions_under_the_checkers_environment():
    """ctest runs this file with GLIBC_ELEMENTARY_ENV (tests/python/CMakeLists.txt): numpy's float64
    sin, cos and arctan2 are then glibc's, so the cuts above are compared bit for bit."""
    if any(os.environ.get(k) != v for k, v in check.GLIBC_ELEMENTARY_ENV.items()):
        pytest.skip("not run with robotarium_export_check.GLIBC_ELEMENTARY_ENV (ctest sets it on x86_64)")
    assert check.numpy_elementary_functions() == "glibc"


def test_the_jumps_of_k_equal_hybridnavs(rps, tmp_path):
    """formation_disc jumps 3 times in its first 2 s onto the active line of the jump QP (and
    Experiment 1 at t = 0): the exported QP solver gives hybridnav's k to the last bits."""
    for scenario, cut in ((BASELINES / "formation_disc.yaml", 70), (PAPER / "experiment1.yaml", 5)):
        main_py = check.export(scenario, tmp_path / scenario.stem / "export")
        _, log, _, _ = check.run_in_rps(main_py, cut)
        check.hybridnav_run(scenario, tmp_path / scenario.stem / "run", cut)
        series = read_csv(tmp_path / scenario.stem / "run" / "timeseries.csv")
        columns = check.load_module(main_py).LOG_COLUMNS
        jumped = log[:, columns.index("jumped")] == 1.0
        assert jumped.any()
        for name in ("gamma1", "gamma2"):
            mine = log[:, columns.index(name)]
            theirs = series[name][: len(mine)]
            assert np.allclose(mine, theirs, rtol=1e-12, atol=0), name


def test_the_jump_qp_is_exact_on_random_problems(rps, tmp_path):
    """The script's jump QP (box + one half-plane in (gamma1, gamma2), Pi quadratic) against a
    fine search of the feasible set: never worse, always feasible when Xi is not empty."""
    main_py = check.export(PAPER / "experiment1.yaml", tmp_path / "export")
    m = check.load_module(main_py)
    rng = np.random.default_rng(7)
    for trial in range(300):
        lo1, lo2 = 10 ** rng.uniform(-3, 1), 10 ** rng.uniform(-3, 1)
        r1 = (lo1, lo1 * 10 ** rng.uniform(0.5, 3), 1.0, float(rng.choice([0.0, 1.0, 3.0])), lo1 * rng.uniform(0, 20))
        r2 = (lo2, lo2 * 10 ** rng.uniform(0.5, 3), 1.0, float(rng.choice([0.0, 1.0, 0.5])), lo2 * rng.uniform(0, 20))
        m.K_RANGES = [r1, r2]
        e = m.Field()
        e.a1, e.a2 = rng.normal(size=2)
        e.rho_scaled = abs(rng.normal())
        k = [rng.uniform(r1[0], r1[1]), rng.uniform(r2[0], r2[1])]
        k_plus, empty = m.jump_map(e, k)
        g1, g2 = k_plus
        assert r1[0] <= g1 <= r1[1] and r2[0] <= g2 <= r2[1]
        G1, G2 = np.meshgrid(np.linspace(r1[0], r1[1], 301), np.linspace(r2[0], r2[1], 301))
        feasible = e.a1 * G1 + e.a2 * G2 <= -e.rho_scaled
        if empty:
            assert not feasible.any()
            continue
        scale = abs(e.a1 * g1) + abs(e.a2 * g2) + e.rho_scaled
        assert e.a1 * g1 + e.a2 * g2 <= -e.rho_scaled + 1e-9 * scale
        if r1[3] == 0 and r2[3] == 0:
            continue
        pi = r1[3] * (G1 - r1[4]) ** 2 + r2[3] * (G2 - r2[4]) ** 2
        best = pi[feasible].min()
        mine = r1[3] * (g1 - r1[4]) ** 2 + r2[3] * (g2 - r2[4]) ** 2
        assert mine <= best * (1 + 1e-9) + 1e-12, (trial, mine, best)


def run_export(scenario, out, *sets):
    cmd = [BINARY, "export", "robotarium", str(scenario), "--out", str(out)]
    for s in sets:
        cmd += ["--set", s]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=60)


@pytest.mark.parametrize("scenario,sets,message", [
    (PAPER / "experiment2.yaml", ["controller.type=external"], "controller.type external has no controller"),
    (PAPER / "experiment2.yaml", ["estimation.pose_filter=kalman"], "estimation.pose_filter: kalman has no export"),
    (PAPER / "experiment2.yaml", ["arena.x_max_m=2"], "is not inside the Robotarium's boundaries"),
    (PAPER / "experiment2.yaml", ["robots[3].x_m=1.58"], "robots[3].x_m"),
    (BASELINES / "swap4.yaml", ["robots[2].x_m=0.702", "robots[2].y_m=0.2"], "too close for the Robotarium's initialization"),
    (PAPER / "experiment2.yaml", ["timing.control_period_s=0.05"], "timing.control_period_s"),
], ids=["external", "pose-filter", "arena", "pose", "init-drive", "period"])
def test_what_has_no_export_is_refused_and_nothing_is_written(tmp_path, scenario, sets, message):
    out = tmp_path / "out"
    r = run_export(scenario, out, *sets)
    assert r.returncode == 2, r.stderr
    assert message in r.stderr
    assert not out.exists()


def test_more_robots_than_the_robotarium_has_are_refused(tmp_path):
    robots = "\n".join(f"  - {{x_m: {-1.2 + 0.4 * (i % 7):.1f}, y_m: {-0.5 + 0.5 * (i // 7):.1f}, theta_rad: 0}}"
                       for i in range(21))
    scenario = tmp_path / "many.yaml"
    scenario.write_text(f"version: 1\ncontroller: {{type: external}}\nrobots:\n{robots}\n")
    r = run_export(scenario, tmp_path / "out")
    assert r.returncode == 2 and "21 robots; the Robotarium has 20" in r.stderr, r.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("sets", [(), ("controller.type=orca",), ("controller.type=barrier_certificate",),
                                  ("controller.barrier=local",)], ids=["hybrid", "orca", "bc", "local"])
def test_the_export_needs_only_numpy_and_rps(tmp_path, sets):
    main_py = check.export(PAPER / "experiment3.yaml", tmp_path, sets)
    imports = {line.split()[1].split(".")[0] for line in main_py.read_text().splitlines()
               if line.lstrip().startswith(("import ", "from "))}
    assert imports <= {"math", "numpy", "rps"}, imports


def test_an_imported_rps_run_is_a_run_folder_with_the_same_metrics(rps, tmp_path):
    scenario = PAPER / "experiment2.yaml"
    main_py = check.export(scenario, tmp_path / "export")
    poses, log, _, _ = check.run_in_rps(main_py, CUT)
    data = main_py.parent / check.load_module(main_py).POSES_FILE
    duration = f"timing.duration_s={CUT * check.TIME_STEP!r}"
    imported = tmp_path / "imported"
    subprocess.run([BINARY, "import", "robotarium", str(data), "--scenario", str(scenario), "--set", duration,
                    "--set", "timing.output_period_s=0.033", "--out", str(imported), "--quiet"], check=True, timeout=60)
    simulated = tmp_path / "simulated"
    check.hybridnav_run(scenario, simulated, CUT)
    traj = read_csv(imported / "trajectory.csv")
    lookahead = 0.1
    for i in range(3):
        rows = traj["robot"] == i + 1
        x = poses[:, 0, i] + lookahead * np.cos(poses[:, 2, i])
        assert np.allclose(traj["x_m"][rows], x, rtol=0, atol=1e-15)
        assert np.array_equal(traj["theta_rad"][rows], poses[:, 2, i])
    # The controller replayed on the measured poses gives the script's own log.
    series = read_csv(imported / "timeseries.csv")
    assert np.allclose(series["V"][:CUT], log[:, 3], rtol=1e-12, atol=0)
    a = json.loads((imported / "summary.json").read_text())
    b = json.loads((simulated / "summary.json").read_text())
    for key in ("min_pair_distance_m", "min_obstacle_clearance_m", "final_V", "mean_speed_mps"):
        assert math.isclose(a[key], b[key], rel_tol=1e-9), key
    for key in ("jump_count", "collisions", "converged", "robots", "sim_time_s"):
        assert a[key] == b[key], key
    events = (imported / "events.csv").read_text()
    assert ",imported," in events
    # The pictures of a run work on it, and the comparison with the simulation.
    out = tmp_path / "pictures"
    subprocess.run([BINARY, "render", str(imported), "--plots", "--out", str(out), "--quiet"], check=True, timeout=120)
    assert (out / "plots" / "V.png").is_file()
    subprocess.run([BINARY, "render", str(simulated), "--compare", str(imported), "--out", str(out), "--quiet"],
                   check=True, timeout=120)
    table = (out / "compare.txt").read_text()
    assert "path distance: largest (m)" in table and "imported" in table
    assert (out / "overlay_compare.png").is_file()


def test_import_refuses_data_that_do_not_fit(tmp_path):
    scenario = PAPER / "experiment2.yaml"
    wrong = tmp_path / "four.npy"
    np.save(wrong, np.zeros((5, 3, 4)))
    r = subprocess.run([BINARY, "import", "robotarium", str(wrong), "--scenario", str(scenario), "--out",
                        str(tmp_path / "run")], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "4 robots" in r.stderr, r.stderr
    ints = tmp_path / "ints.npy"
    np.save(ints, np.zeros((5, 3, 3), dtype=np.int32))
    r = subprocess.run([BINARY, "import", "robotarium", str(ints), "--scenario", str(scenario), "--out",
                        str(tmp_path / "run")], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "not float64" in r.stderr, r.stderr
    assert not (tmp_path / "run").exists()
    # A run cut short: the rows not reached are NaN; the import keeps the whole samples and says so.
    cut = np.full((10, 3, 3), np.nan)
    cut[:4] = [[[-0.4, 0.0, 0.5], [0.5, 0.4, 0.6], [math.pi, math.pi / 2, -math.pi / 2]]] * 4
    short = tmp_path / "short.npy"
    np.save(short, cut)
    subprocess.run([BINARY, "import", "robotarium", str(short), "--scenario", str(scenario), "--out",
                    str(tmp_path / "run"), "--quiet"], check=True, timeout=60)
    assert "the data end here" in (tmp_path / "run" / "events.csv").read_text()
