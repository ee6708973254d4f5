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
