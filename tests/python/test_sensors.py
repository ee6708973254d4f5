"""Scenarios driven from Python (controller.type external, load_scenario(text=), segments) and the
Robotarium's sensors on Simulation: shapes, values, replay, and rps's range geometry reproduced."""
import os
import pathlib
import sys

import numpy as np
import pytest

import hybridnav
from conftest import SOURCE_DIR

WALL = """\
version: 1
name: wall
controller: {type: external}
timing: {duration_s: 3}
robots:
  - {x_m: 0.01, y_m: 0.0, theta_rad: 0, lookahead_m: 0.01}
  - {x_m: 0.01, y_m: 0.6, theta_rad: 0, lookahead_m: 0.01}
segments:
  - {from_m: [0.4, -0.3], to_m: [0.4, 0.3]}
"""


def rps_dir():
    d = pathlib.Path(os.environ.get("HYBRIDNAV_RPS_DIR", SOURCE_DIR.parent / "shared" / "robotarium_python_simulator"))
    return d if (d / "rps" / "utilities" / "sensors.py").is_file() else None


def test_load_scenario_from_text_has_located_errors():
    s = hybridnav.load_scenario(text=WALL)
    assert s.path == "<text>" and s.robot_count == 2
    bad = WALL.replace("lookahead_m: 0.01}\n  - {x_m: 0.01, y_m: 0.6", "lookahead_m: 0.01, colour: red}\n  - {x_m: 0.01, y_m: 0.6")
    with pytest.raises(hybridnav.ScenarioError, match=r"^<text>:6:60: error: robots\[1\]\.colour: unknown key"):
        hybridnav.load_scenario(text=bad)
    with pytest.raises(hybridnav.ScenarioError, match=r"^mine\.yaml:4:22: error: timing\.duration_s"):
        hybridnav.load_scenario(text=WALL.replace("duration_s: 3", "duration_s: -3"), name="mine.yaml")
    with pytest.raises(hybridnav.ScenarioError, match="no target set"):
        hybridnav.load_scenario(text=WALL.replace("controller: {type: external}\n", ""))
    with pytest.raises(TypeError):
        hybridnav.load_scenario()
    with pytest.raises(TypeError):
        hybridnav.load_scenario("x.yaml", text=WALL)
    # Overrides apply to text as to files.
    assert hybridnav.load_scenario(text=WALL, overrides={"timing.duration_s": "1"}).duration_s == 1.0


def test_a_python_driven_scenario_without_patrol_runs_and_records_a_run_folder(tmp_path):
    s = hybridnav.load_scenario(text=WALL)
    r = hybridnav.run(s, out=tmp_path / "run")
    assert r["ok"]
    assert (tmp_path / "run" / "summary.json").is_file() and (tmp_path / "run" / "trajectory.csv").is_file()
    assert r["summary"]["final_V"] is None and r["summary"]["converged"] is False
    assert r["summary"]["controller"] == "external"
    # Driven from Python into the segment: the contact is recorded against "segment 1".
    sim = hybridnav.Simulation(s)
    obs = sim.reset()
    while not obs["finished"]:
        obs = sim.step_unicycle(np.array([0.15, 0.15]), np.array([0.0, 0.0]))
    summary = sim.summary()
    assert summary["contacts_robot_obstacle"] >= 1
    assert summary["final_V"] is None
    assert any(e == (1, "segment 1") for e in obs["contacts"])
    assert obs["positions"][1, 0] > 0.4  # robot 2 passed above the segment's end


@pytest.mark.parametrize("mode", ["physics", "kinematic"])
def test_sensor_readings_have_rps_shapes_and_values(mode):
    # The kinematic point model's heading is the direction P moves; the unicycle's is the robot's.
    s = hybridnav.load_scenario(text=WALL, overrides={"kinematic.model": "unicycle"})
    sim = hybridnav.Simulation(s, mode=mode, seed=5)
    sim.reset()
    d = sim.get_distances()
    assert d.shape == (7, 2) and d.dtype == np.float64
    assert np.all((d == -1) | ((d >= 0) & (d <= 1.2)))
    # Robot 1's front sensor (0.06 m ahead of its axle) sees the segment at x = 0.4 (physics: its
    # face 5 mm nearer), within rps's 3 % error, unless this reading dropped out or is an outlier.
    readings = []
    for _ in range(40):
        sim.step_unicycle(np.zeros(2), np.zeros(2))
        readings.append(sim.get_distances()[3, 0])
    readings = np.array(readings)
    good = readings[np.abs(readings - 0.34) < 0.05]
    assert len(good) >= 30
    assert abs(np.median(good) - (0.335 if mode == "physics" else 0.34)) < 0.01
    enc = sim.get_encoders()
    assert enc.shape == (2, 2) and enc.dtype == np.int32
    for _ in range(30):
        sim.step_unicycle(np.array([0.1, 0.0]), np.array([0.0, 1.0]))
    enc = sim.get_encoders()
    k = 28 * 100.37 / (2 * np.pi)
    assert enc[0, 0] == pytest.approx(30 * 0.033 * 0.1 / 0.016 * k, rel=0.02)  # driving forward
    assert enc[1, 1] - enc[0, 1] == pytest.approx(2 * 30 * 0.033 * 0.105 / 2 / 0.016 * k, rel=0.02)  # turning
    gyros, acc, mag, ori = sim.get_gyros(), sim.get_accelerations(), sim.get_magnetic_fields(), sim.get_orientations()
    assert gyros.shape == acc.shape == mag.shape == (3, 2) and ori.shape == (2,)
    assert gyros[2, 1] == pytest.approx(1.0, abs=0.05)
    assert np.all(np.abs(acc[2] + 9.81) < 0.3)
    assert np.all((ori >= 0) & (ori < 360))
    heading_deg = np.degrees(sim.observation()["headings"][1]) % 360
    assert abs((ori[1] - heading_deg + 180) % 360 - 180) < 2.0
    assert np.all(np.abs(mag[2] + 39.86) < 25)


def test_sensor_noise_replays_with_the_seed():
    def record(seed):
        sim = hybridnav.Simulation(hybridnav.load_scenario(text=WALL), seed=seed)
        sim.reset()
        out = []
        for _ in range(5):
            sim.step_unicycle(np.array([0.05, 0.05]), np.array([0.0, 0.2]))
            out += [sim.get_distances(), sim.get_encoders(), sim.get_accelerations(), sim.get_orientations()]
        return out

    a, b, c = record(3), record(3), record(4)
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    assert not all(np.array_equal(x, y) for x, y in zip(a, c))


def rps_sensors():
    d = rps_dir()
    if d is None:
        pytest.skip("rps not found at ../shared/robotarium_python_simulator (set HYBRIDNAV_RPS_DIR)")
    sys.path.insert(0, str(d))
    from rps.utilities import sensors

    return sensors


def random_world(rng, n=6, m=5):
    poses = np.vstack([rng.uniform(-1.2, 1.2, n), rng.uniform(-0.8, 0.8, n), rng.uniform(-np.pi, np.pi, n)])
    obstacles = rng.uniform(-1.5, 1.5, (m, 2, 2))
    return poses, obstacles


def test_range_geometry_is_rps_geometry():
    sensors = rps_sensors()
    model = hybridnav.ROBOTARIUM_SENSOR_MODEL
    orientation = np.array(model["distance_sensors_orientation"]).T  # (3, 7) as rps's
    rng = np.random.default_rng(11)
    for _ in range(20):
        poses, obstacles = random_world(rng)
        ours = hybridnav.robotarium_range_geometry(poses, obstacles)
        theirs = sensors.simulate_distance_sensors(poses, obstacles, orientation, model["robot_diameter_m"],
                                                   model["center_offset_m"], model["range_m"], 0.0, 0.0, 0.0)
        truth = np.where(ours < model["range_m"], ours, -1.0)
        assert np.max(np.abs(truth - theirs)) < 1e-12
        assert np.sum(theirs >= 0) > 0


def test_rps_noise_reproduced_from_the_geometry_and_numpy_draws():
    # What hybridnav.robotarium does in mode="robotarium": the geometry here, rps's draws from
    # np.random in rps's order; the readings equal rps's own, draw for draw.
    sensors = rps_sensors()
    model = hybridnav.ROBOTARIUM_SENSOR_MODEL
    orientation = np.array(model["distance_sensors_orientation"]).T
    rng = np.random.default_rng(12)
    rho = model["range_m"]
    for seed in range(5):
        poses, obstacles = random_world(rng)
        np.random.seed(seed)
        theirs = sensors.simulate_distance_sensors(poses, obstacles, orientation, model["robot_diameter_m"],
                                                   model["center_offset_m"], rho, model["error_fraction"],
                                                   model["dropout_probability"], model["outlier_probability"])
        np.random.seed(seed)
        truth = hybridnav.robotarium_range_geometry(poses, obstacles)
        ours = np.full(truth.shape, -1.0)
        for i in range(truth.shape[1]):
            for j in range(truth.shape[0]):
                t = truth[j, i]
                if t < rho:
                    if np.random.rand() < model["dropout_probability"]:
                        continue
                    if np.random.rand() < model["outlier_probability"]:
                        ours[j, i] = np.random.uniform(0, rho)
                    else:
                        ours[j, i] = np.clip(t + model["error_fraction"] * t * np.random.randn(), 0, rho)
        assert np.max(np.abs(ours - theirs)) < 1e-12
