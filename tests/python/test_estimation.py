"""The estimation layer (docs/estimation.md) for Python-driven robots and the Robotarium facade:
the observation's measured poses are the filter's estimate, and the wheel commands are corrected
by the online calibration (logged in the run folder's timeseries.csv)."""

import csv

import numpy as np

import hybridnav
from hybridnav import robotarium

ESTIMATION = """
noise: {pose_sigma_m: 0.01, wheel_radius_sigma: 0.05, axle_length_sigma: 0.05}
estimation: {pose_filter: %s, wheel_calibration: %s}
"""

SCENARIO = """
version: 1
name: python estimation
seed: 4
robots:
  - {x_m: -0.5, y_m: 0.0, theta_rad: 0}
  - {x_m: 0.5, y_m: 0.3, theta_rad: pi}
controller: {type: external}
timing: {duration_s: 40}
""" + ESTIMATION


def errors(filter_mode):
    s = hybridnav.load_scenario(text=SCENARIO % (filter_mode, "online"))
    sim = hybridnav.Simulation(s, seed=4)
    obs = sim.reset()
    measured, true = [], []
    k = 0
    while not obs["finished"]:
        t = k * 0.033
        obs = sim.step_unicycle(np.array([0.1, 0.1]), np.array([0.5 + 0.3 * np.sin(t / 3), 0.4]))
        if t > 5:
            measured.append(np.asarray(obs["measured_positions"]).reshape(-1, 2))
            true.append(np.asarray(obs["positions"]).reshape(-1, 2))
        k += 1
    d = np.linalg.norm(np.array(measured) - np.array(true), axis=2)
    return float(np.sqrt(np.mean(d ** 2)))


def test_python_observation_reads_the_filter():
    raw = errors("none")
    filtered = errors("kalman")
    assert raw > 0.012  # 10 mm per coordinate: about 14 mm in the plane
    assert filtered < raw / 4, (raw, filtered)


def facade_tracking_error(tmp_path, calibration):
    """Mean |actual - commanded| of (v, w) over the last half of 20 s of a patrol of changing
    curvature through the facade (physics mode), from the run folder's trajectory.csv."""
    out = tmp_path / calibration
    r = robotarium.Robotarium(number_of_robots=2, show_figure=False, sim_in_real_time=False,
                              skip_initialization=True, mode="physics", seed=2, out=out,
                              initial_conditions=np.array([[-0.5, 0.5], [0.0, 0.3], [0.0, np.pi]]),
                              scenario="version: 1\nname: facade\n" + ESTIMATION % ("kalman", calibration))
    for k in range(600):
        r.get_poses()
        w = 0.5 + 0.4 * np.sin(k * 0.033 / 3)
        r.set_velocities(np.arange(2), np.array([[0.08, 0.08], [w, -w]]))
        r.step()
    r.save()
    with open(out / "trajectory.csv", newline="") as f:
        rows = [x for x in csv.DictReader(f) if 10.0 < float(x["t_s"]) < 19.9]
    dv = np.mean([abs(float(x["v_mps"]) - float(x["v_cmd_mps"])) for x in rows])
    dw = np.mean([abs(float(x["omega_radps"]) - float(x["omega_cmd_radps"])) for x in rows])
    return dv, dw


def test_robotarium_facade_corrects_the_wheels(tmp_path):
    dv0, dw0 = facade_tracking_error(tmp_path, "none")
    dv1, dw1 = facade_tracking_error(tmp_path, "online")
    # 5 % calibration errors: the robots do what the script asked much more closely once corrected.
    assert dv1 < dv0 / 2 and dw1 < dw0 / 2, (dv0, dv1, dw0, dw1)


def test_robotarium_facade_logs_the_estimates(tmp_path):
    """The facade's run folder has timeseries.csv, written through the run's own loop and
    observers: the filter's innovation and errors and the calibration's estimates, every output period."""
    facade_tracking_error(tmp_path, "online")
    with open(tmp_path / "online" / "timeseries.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert rows and {"filter_innovation_max_m", "filter_error_max_m", "measurement_error_max_m",
                     "wheel_radius_left_m_2", "axle_length_m_2", "calibration_error_max"} <= set(rows[0])
    assert len(rows) >= 150  # 19.8 s at the default output period of 0.1 s
    late = [x for x in rows if float(x["t_s"]) > 5.0]
    filtered = np.mean([float(x["filter_error_max_m"]) for x in late])
    raw = np.mean([float(x["measurement_error_max_m"]) for x in late])
    assert filtered < raw / 2, (filtered, raw)
    # The calibration's estimates move away from the nominal body towards the drawn 5 % errors.
    assert float(late[-1]["calibration_error_max"]) < float(rows[0]["calibration_error_max"])


def test_python_run_folder_has_the_same_timeseries_as_hybridnav_run(tmp_path):
    """Simulation.write_run's timeseries.csv (estimation columns included) is the file `hybridnav run`
    writes for the same scenario, row for row: both come from the run's own observer."""
    from conftest import EXPERIMENT2, NOISY, cli_run
    overrides = dict(NOISY, **{"estimation.pose_filter": "kalman", "estimation.wheel_calibration": "online"})
    cli_dir = cli_run(EXPERIMENT2, tmp_path / "cli", overrides.items())
    with hybridnav.Simulation(hybridnav.load_scenario(EXPERIMENT2, overrides)) as sim:
        obs = sim.reset()
        while not obs["finished"]:
            obs = sim.step(sim.controller_command(obs))
        sim.write_run(tmp_path / "python")
    cli = (cli_dir / "timeseries.csv").read_text()
    assert "filter_innovation_max_m" in cli.splitlines()[0] and "calibration_error_max" in cli.splitlines()[0]
    assert (tmp_path / "python" / "timeseries.csv").read_text() == cli
