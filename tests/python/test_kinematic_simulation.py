"""hybridnav.Simulation(mode="kinematic"): stepping the sampled kinematic loop from Python."""
import json
import math
import warnings

import numpy as np
import pytest

import hybridnav
from conftest import EXPERIMENT1, EXPERIMENT2, SOURCE_DIR, cli_run, read_csv

EXAMPLE2 = SOURCE_DIR / "scenarios" / "paper" / "example2.yaml"  # the point model


def kinematic_sim(scenario, overrides, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # the sampled-loop notice of the hybrid controller
        return hybridnav.Simulation(hybridnav.load_scenario(scenario, overrides), mode="kinematic", **kwargs)


@pytest.mark.parametrize("scenario, controller, duration", [(EXPERIMENT1, "hybrid", "30"), (EXPERIMENT2, "orca", "10"),
                                                            (EXAMPLE2, "hybrid", "30")])
def test_the_builtin_controller_through_step_reproduces_the_sampled_cli_run(scenario, controller, duration, tmp_path):
    overrides = {"timing.duration_s": duration, "controller.type": controller}
    cli_dir = cli_run(scenario, tmp_path, list(overrides.items()) + [("kinematic.integrator", "sampled")],
                      mode="kinematic")
    csv = read_csv(cli_dir / "trajectory.csv")
    # The scenario's own integrator (continuous for the hybrid controller) is replaced by the sampled loop.
    with kinematic_sim(scenario, overrides) as sim:
        obs = sim.reset()
        seen = [obs]
        while not obs["finished"]:
            obs = sim.step(sim.controller_command(obs))
            seen.append(obs)
        assert len(seen) == sim.tick_count + 1
        traj = sim.trajectory()
        assert list(traj) == list(csv)
        for column in csv:
            np.testing.assert_array_equal(traj[column], csv[column], err_msg=column)
        # The observations at the logged times are those rows; the controller sees the true poses.
        n = sim.robot_count
        by_time = {o["t_s"]: o for o in seen}
        for k in range(0, len(csv["t_s"]), n):
            o = by_time[csv["t_s"][k]]
            np.testing.assert_array_equal(o["positions"][:, 0], csv["x_m"][k : k + n])
            np.testing.assert_array_equal(o["measured_positions"][:, 1], csv["y_m"][k : k + n])
            np.testing.assert_array_equal(o["headings"], csv["theta_rad"][k : k + n])
        summary = sim.summary()
        events = sim.events()
    cli = json.loads((cli_dir / "summary.json").read_text())
    for key in ("wall_time_s", "real_time_factor", "scenario_file"):
        summary.pop(key), cli.pop(key)
    assert summary == cli
    assert summary["kinematic_integrator"] == "sampled"
    with open(cli_dir / "events.csv") as f:
        rows = [line.rstrip("\n").split(",", 2) for line in f.readlines()[1:]]
    assert list(events["kind"]) == [r[1] for r in rows]
    np.testing.assert_array_equal(events["t_s"], [float(r[0]) for r in rows])
    if scenario == EXPERIMENT1:
        assert "jump" in list(events["kind"])  # the run exercised a jump of k


def test_a_continuous_integrator_is_replaced_with_a_warning():
    s = hybridnav.load_scenario(EXPERIMENT2, {"timing.duration_s": "1"})
    with pytest.warns(UserWarning, match="sampled loop"):
        sim = hybridnav.Simulation(s, mode="kinematic")
    assert sim.mode == "kinematic"
    sampled = hybridnav.load_scenario(EXPERIMENT2, {"timing.duration_s": "1", "kinematic.integrator": "sampled"})
    orca = hybridnav.load_scenario(EXPERIMENT2, {"timing.duration_s": "1", "controller.type": "orca"})
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no notice when the run is sampled anyway
        hybridnav.Simulation(sampled, mode="kinematic")
        hybridnav.Simulation(orca, mode="kinematic")


def test_commands_move_the_robots_exactly():
    # Unicycles: (v, 0) moves the axle, and P with it, straight along the heading.
    sim = kinematic_sim(EXPERIMENT2, {"timing.duration_s": "3"})
    start = sim.reset()
    for _ in range(30):
        obs = sim.step_unicycle(np.full(3, 0.05), np.zeros(3))
    heading = np.stack([np.cos(start["headings"]), np.sin(start["headings"])], axis=1)
    np.testing.assert_allclose(obs["positions"] - start["positions"], 0.05 * 30 * sim.control_period_s * heading,
                               atol=1e-12)
    np.testing.assert_allclose(obs["velocities"], np.tile([0.05, 0.0], (3, 1)))
    assert not obs["saturated"].any() and obs["contacts"] == []
    # Points: a velocity of P is applied as it is.
    sim = kinematic_sim(EXAMPLE2, {"timing.duration_s": "3"})
    start = sim.reset()
    u = np.array([[0.04, 0.0], [0.0, -0.03], [0.01, 0.02]])
    for _ in range(30):
        obs = sim.step_single_integrator(u)
    np.testing.assert_allclose(obs["positions"] - start["positions"], 30 * sim.control_period_s * u, atol=1e-12)
    np.testing.assert_allclose(obs["headings"], np.arctan2(u[:, 1], u[:, 0]))
    # Wheel speeds are the differential drive's (v, w): equal wheels drive a point along its heading.
    before = sim.observation()
    obs = sim.step(np.full((3, 2), 1.0))
    moved = obs["positions"] - before["positions"]
    np.testing.assert_allclose(np.arctan2(moved[:, 1], moved[:, 0]), before["headings"], atol=1e-9)


def test_bad_input_raises_and_leaves_the_simulation_usable():
    sim = kinematic_sim(EXPERIMENT2, {"timing.duration_s": "0.2"})
    sim.reset()
    with pytest.raises(ValueError, match=r"shape \(3, 2\).*got \(2, 2\)"):
        sim.step(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="wheel_speeds: robot 2: the left wheel speed nan is not finite"):
        sim.step([[0, 0], [math.nan, 0], [0, 0]])
    with pytest.raises(ValueError, match="not finite"):
        sim.step_unicycle([0, 0, math.inf], [0, 0, 0])
    with pytest.raises(ValueError, match="not finite"):
        sim.step_single_integrator([[0, 0], [0, 0], [0, math.nan]])
    with pytest.raises(ValueError, match=r"shape \(3,\)"):
        sim.step_unicycle([0, 0], [0, 0, 0])
    with pytest.raises(TypeError):
        sim.step([["a", "b"]] * 3)
    with pytest.raises(ValueError, match="measured_positions"):
        sim.controller_command({"measured_positions": np.zeros((1, 2)), "measured_headings": np.zeros(3)})
    assert sim.tick == 0  # nothing happened
    obs = sim.observation()
    while not obs["finished"]:
        obs = sim.step(sim.controller_command())
    assert sim.tick == sim.tick_count == 7
    with pytest.raises(hybridnav.SimulationEnded, match="has ended"):
        sim.step_single_integrator(np.zeros((3, 2)))
    with pytest.raises(hybridnav.SimulationEnded):
        sim.controller_command()
    assert sim.summary()["status"] == "ok"
    assert sim.reset()["tick"] == 0
    # A hypothetical observation far away is refused and changes nothing (test_arguments.py has
    # a failure inside the run).
    far = dict(sim.observation(), measured_positions=np.full((3, 2), 1e200))
    with pytest.raises(ValueError, match="beyond the limit"):
        sim.controller_command(far)
    assert sim.summary()["status"] == "ok"
    assert sim.step(sim.controller_command())["tick"] == 1
    sim.close()
    with pytest.raises(hybridnav.SimulationClosed):
        sim.step(np.zeros((3, 2)))
    with pytest.raises(ValueError, match="physics.*kinematic"):
        hybridnav.Simulation(EXPERIMENT2, mode="kinematc")


def test_snapshot_of_a_kinematic_run(tmp_path):
    sim = kinematic_sim(EXPERIMENT2, {"timing.duration_s": "1"})
    sim.reset()
    for _ in range(10):
        sim.step(sim.controller_command())
    data = open(sim.snapshot(tmp_path / "now.png", size=(320, 200)), "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
