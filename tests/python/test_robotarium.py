"""hybridnav.robotarium without rps: rps's rules, messages, thresholding, checks and report, the
modes, the initialization drive with hybridnav's own tools, the sensors, out= (docs/robotarium.md)."""

import math
import os
import subprocess

import numpy as np
import pytest

from conftest import BINARY
from hybridnav import robotarium

TWO = np.array([[-0.5, 0.5], [0.0, 0.0], [0.0, math.pi]])


def make(mode="robotarium", **kw):
    args = dict(number_of_robots=2, show_figure=False, sim_in_real_time=False, skip_initialization=True,
                initial_conditions=TWO.copy(), mode=mode)
    args.update(kw)
    return robotarium.Robotarium(**args)


def step(r, v, w):
    x = r.get_poses()
    r.set_velocities(np.arange(r.number_of_robots), np.vstack([v, w]).astype(float))
    r.step()
    return x


def test_constructor_checks_are_rps_s():
    with pytest.raises(AssertionError, match="NumberOfRobots must be an integer. Received type float."):
        robotarium.Robotarium(number_of_robots=2.0)
    with pytest.raises(AssertionError, match="ShowFigure must be a boolean"):
        robotarium.Robotarium(number_of_robots=2, show_figure=1)
    with pytest.raises(AssertionError, match="InitialConditions must be a numpy ndarray. Received type list."):
        robotarium.Robotarium(number_of_robots=2, initial_conditions=[[0], [0], [0]])
    with pytest.raises(ValueError, match='mode must be "physics", "kinematic" or "robotarium"'):
        make(mode="euler")
    assert robotarium.Robotarium.TIME_STEP == 0.033 and robotarium.Robotarium.MAX_WHEEL_VELOCITY == 12.5


def test_once_per_step_rules():
    r = make()
    r.get_poses()
    with pytest.raises(AssertionError, match=r"Can only call get_poses\(\) once per call of step\(\)!"):
        r.get_poses()
    r.step()
    with pytest.raises(AssertionError, match=r"Make sure you call get_poses before calling step\(\)!"):
        r.step()
    with pytest.raises(AssertionError, match=r"Column count of velocities \(3\) must be <= number_of_robots \(2\)"):
        r.set_velocities(np.arange(3), np.zeros((2, 3)))


def test_robotarium_mode_is_forward_euler_with_thresholded_wheels():
    r = make()
    step(r, [0.1, 0.1], [0.5, 0.0])
    x = step(r, [0.1, 0.1], [0.5, 0.0])
    dt = r.TIME_STEP
    # After one Euler step from (-0.5, 0, 0) with (0.1, 0.5): x += dt v cos(0), theta += dt w.
    assert x[0, 0] == pytest.approx(-0.5 + dt * 0.1, abs=1e-15)
    assert x[2, 0] == pytest.approx(dt * 0.5, abs=1e-15)
    # 1 m/s asks 62.5 rad/s of both wheels: clipped to 12.5 rad/s = 0.2 m/s; counted once.
    before = step(r, [1.0, 0.0], [0.0, 0.0])
    after = r.get_poses()
    assert np.hypot(*(after[:2, 0] - before[:2, 0])) == pytest.approx(0.2 * dt, rel=1e-12)
    r.set_velocities(np.arange(2), np.zeros((2, 2)))
    r.step()
    assert r.errors == {"exceeded_actuator_limits": 1}


def test_checks_count_as_rps_and_debug_reports_them(capsys):
    close = np.array([[0.0, 0.1], [0.0, 0.0], [0.0, 0.0]])
    r = make(initial_conditions=close)
    for _ in range(3):
        step(r, [0.0, 0.0], [0.0, 0.0])
    out = make(initial_conditions=np.array([[1.7, 0.0], [0.0, 0.5], [0.0, 0.0]]))
    step(out, [0.0, 0.0], [0.0, 0.0])
    assert r.errors == {"robots_too_close": 3} and out.errors == {"robots_outside_boundaries": 1}
    r.debug()
    text = capsys.readouterr().out
    assert "Errors detected, your script will NOT run on the Robotarium!" in text
    assert "Simulation had 3 time steps where robots were too close" in text


@pytest.mark.parametrize("mode", ["physics", "kinematic"])
def test_hybridnav_modes_drive_the_robots(mode, tmp_path):
    r = make(mode=mode, out=tmp_path / "run", seed=3)
    for _ in range(60):
        x = step(r, [0.1, 0.1], [0.0, 0.0])
    # Both robots drove toward each other along x (physics: a little less, the wheels spin up).
    assert 0.12 < x[0, 0] + 0.5 < 0.2 and 0.12 < 0.5 - x[0, 1] < 0.2
    assert np.all(np.abs(x[1]) < 0.01)
    assert r.errors == {}
    enc = r.get_encoders()
    expected = 0.1 / r.WHEEL_RADIUS * 60 * r.TIME_STEP * r.ENCODER_COUNTS_PER_REVOLUTION * r.MOTOR_GEAR_RATIO / (2 * math.pi)
    assert np.all(np.abs(enc - expected) < 0.15 * expected)
    assert r.get_accelerations()[2] == pytest.approx([-9.81, -9.81], abs=0.3)
    assert np.all(np.abs(r.get_gyros()[2]) < 0.05)
    r.debug()
    assert (tmp_path / "run" / "trajectory.csv").exists() and (tmp_path / "run" / "summary.json").exists()
    subprocess.run([BINARY, "render", str(tmp_path / "run")], check=True, capture_output=True, timeout=120)
    assert (tmp_path / "run" / "overview.png").exists()


def test_initialization_drive_with_hybridnav_s_own_tools(capsys):
    # rps is not importable here: the drive uses hybridnav.robotarium_init's controller and barrier.
    np.random.seed(2)
    import random
    random.seed(2)
    goal = np.array([[-0.4, 0.4], [0.2, -0.2], [0.0, math.pi / 2]])
    r = robotarium.Robotarium(number_of_robots=2, show_figure=False, sim_in_real_time=False, initial_conditions=goal,
                              mode="robotarium")
    x = r.get_poses()
    assert np.all(np.hypot(*(x[:2] - goal[:2])) <= 0.05)
    assert "At initial conditions... Starting Experiment" in capsys.readouterr().out
    r.step()
    assert r.errors == {}


@pytest.mark.parametrize("mode,physical", [("robotarium", False), ("physics", False), ("physics", True),
                                           ("kinematic", False)])
def test_range_sensors_see_segments(mode, physical):
    wall = np.array([[[0.0, -1.0], [0.0, 1.0]]])
    r = make(mode=mode, use_distance_sensors=True, obstacles=wall, physical_obstacles=physical,
             initial_conditions=np.array([[-0.5, 0.9], [0.0, 0.9], [0.0, 0.0]]))
    hits = []
    for _ in range(40):
        step(r, [0.0, 0.0], [0.0, 0.0])
        hits.append(r.get_distances()[3, 0])  # robot 1's front sensor, 0.05 m ahead of its centre
    assert r.get_distance_endpoints().shape == (2, 7, 2)
    hits = np.array(hits)
    good = hits[hits >= 0]
    true = 0.5 - r.CENTER_OFFSET - 0.05 - (0.005 if physical else 0.0)  # a physical segment is 0.01 m thick
    assert len(good) > 30 and abs(np.median(good) - true) < 0.02


def test_physical_obstacles_stop_the_robots():
    wall = np.array([[[0.0, -1.0], [0.0, 1.0]]])
    for physical, passes in ((True, False), (False, True)):
        r = make(mode="physics", obstacles=wall, physical_obstacles=physical,
                 initial_conditions=np.array([[-0.3, 0.9], [0.0, 0.9], [0.0, 0.0]]))
        for _ in range(150):
            x = step(r, [0.15, 0.0], [0.0, 0.0])
        assert (x[0, 0] > 0.1) == passes, x[:, 0]


def test_step_limit(monkeypatch):
    monkeypatch.setenv("HYBRIDNAV_ROBOTARIUM_MAX_STEPS", "5")
    r = make()
    for _ in range(5):
        step(r, [0.0, 0.0], [0.0, 0.0])
    r.get_poses()
    with pytest.raises(robotarium.StepLimitReached) as e:
        r.step()
    assert e.value.code == 0


@pytest.mark.parametrize("mode", ["physics", "kinematic"])
def test_robots_starting_too_close_are_counted_not_refused(mode):
    r = make(mode=mode, initial_conditions=np.array([[0.0, 0.12], [0.0, 0.0], [0.0, 0.0]]))
    for _ in range(3):
        step(r, [0.0, 0.0], [0.0, 0.0])
    assert r.errors == {"robots_too_close": 3}


def test_robotarium_mode_records_a_run_folder(tmp_path):
    r = make(out=tmp_path / "run")
    for k in range(50):
        x = step(r, [0.1, 0.15], [0.4, -0.3])
    x = r.get_poses()
    r.set_velocities(np.arange(2), np.zeros((2, 2)))
    r.step()
    r.debug()
    import json
    import conftest
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["kinematic_integrator"] == "robotarium"
    t = conftest.read_csv(tmp_path / "run" / "trajectory.csv")
    last = t["t_s"] == t["t_s"].max()
    # The recorded P (0.025 m ahead of the axle) of the last row is the facade's pose moved ahead.
    p = np.column_stack([t["x_m"][last], t["y_m"][last]])
    expected = (x[:2] + r.COLLISION_OFFSET * np.vstack([np.cos(x[2]), np.sin(x[2])])).T
    assert np.max(np.abs(p - expected)) < 1e-9
    subprocess.run([BINARY, "render", str(tmp_path / "run")], check=True, capture_output=True, timeout=120)
