"""hybridnav.Simulation: stepping the physics run from Python."""
import json
import math

import numpy as np
import pytest

import hybridnav
from conftest import EXPERIMENT1, EXPERIMENT2, NOISY, cli_run, read_csv


@pytest.fixture(scope="module")
def noisy():
    return hybridnav.load_scenario(EXPERIMENT2, NOISY)


def drive_with_builtin_controller(sim):
    obs = sim.reset()
    seen = [obs]
    while not obs["finished"]:
        obs = sim.step(sim.controller_command(obs))
        seen.append(obs)
    return seen


@pytest.mark.parametrize("scenario, controller", [(EXPERIMENT2, "hybrid"), (EXPERIMENT2, "orca"),
                                                  (EXPERIMENT2, "barrier_certificate"), (EXPERIMENT1, "hybrid")])
def test_the_builtin_controller_through_step_reproduces_hybridnav_run(scenario, controller, noisy_cli_run, tmp_path):
    overrides = dict(NOISY, **{"controller.type": controller})
    if scenario == EXPERIMENT2 and controller == "hybrid":
        cli_dir = noisy_cli_run
    else:
        cli_dir = cli_run(scenario, tmp_path, overrides.items())
    csv = read_csv(cli_dir / "trajectory.csv")
    with hybridnav.Simulation(hybridnav.load_scenario(scenario, overrides)) as sim:
        n = sim.robot_count
        seen = drive_with_builtin_controller(sim)
        assert len(seen) == sim.tick_count + 1
        # Every logged row, tick by tick: true and measured poses, commands, wheel speeds.
        traj = sim.trajectory()
        for column in csv:
            np.testing.assert_array_equal(traj[column], csv[column], err_msg=column)
        # The observations at the logged ticks are those rows (one row per robot and time).
        by_time = {o["t_s"]: o for o in seen}
        for k in range(0, len(csv["t_s"]), n):
            o = by_time[csv["t_s"][k]]
            np.testing.assert_array_equal(o["positions"][:, 0], csv["x_m"][k : k + n])
            np.testing.assert_array_equal(o["measured_positions"][:, 1], csv["measured_y_m"][k : k + n])
            np.testing.assert_array_equal(o["measured_headings"], csv["measured_theta_rad"][k : k + n])
        summary = sim.summary()
        kinds = list(sim.events()["kind"])
    cli = json.loads((cli_dir / "summary.json").read_text())
    for key in ("wall_time_s", "real_time_factor", "scenario_file"):
        summary.pop(key), cli.pop(key)
    assert summary == cli
    with open(cli_dir / "events.csv") as f:
        assert kinds == [line.split(",")[1] for line in f.readlines()[1:]]


def test_noise_is_seeded_and_replays(noisy):
    a = hybridnav.Simulation(noisy, seed=5)
    b = hybridnav.Simulation(noisy, seed=5)
    c = hybridnav.Simulation(noisy, seed=6)
    oa, ob, oc = a.reset(), b.reset(), c.reset()
    np.testing.assert_array_equal(oa["measured_positions"], ob["measured_positions"])
    assert not np.array_equal(oa["measured_positions"], oc["measured_positions"])
    # The true pose starts where the scenario says; the measurement is off by about sigma.
    np.testing.assert_allclose(oa["positions"], [[-0.5, 0.5], [0.0, 0.5], [0.5, 0.5]], atol=1e-9)
    assert 0 < np.abs(oa["measured_positions"] - oa["positions"]).max() < 0.05
    # reset() starts the same run again.
    first = a.step([[1.0, 2.0]] * 3)
    again = a.reset()
    np.testing.assert_array_equal(again["measured_positions"], oa["measured_positions"])
    assert not np.array_equal(first["positions"], again["positions"])


def test_unicycle_and_single_integrator_commands_move_the_robots():
    s = hybridnav.load_scenario(EXPERIMENT2, {"timing.duration_s": "3"})
    sim = hybridnav.Simulation(s)
    start = sim.reset()
    for _ in range(30):  # about 1 s at 0.05 m/s straight ahead
        obs = sim.step_unicycle(np.full(3, 0.05), np.zeros(3))
    moved = obs["positions"] - start["positions"]
    heading = np.stack([np.cos(start["headings"]), np.sin(start["headings"])], axis=1)
    along = np.sum(moved * heading, axis=1)
    assert np.all(np.abs(along - 0.05 * 30 * sim.control_period_s) < 0.01), along
    assert np.all(np.abs(obs["velocities"][:, 0] - 0.05) < 0.005)
    # A velocity of the point P in +x, whatever the heading (26).
    sim.reset()
    for _ in range(30):
        obs = sim.step_single_integrator(np.tile([0.04, 0.0], (3, 1)))
    moved = obs["positions"] - start["positions"]
    assert np.all(np.abs(moved[:, 0] - 0.04 * 30 * sim.control_period_s) < 0.012), moved
    assert np.all(np.abs(moved[:, 1]) < 0.01), moved


def test_saturation_is_reported():
    sim = hybridnav.Simulation(hybridnav.load_scenario(EXPERIMENT2, {"timing.duration_s": "1"}))
    sim.reset()
    obs = sim.step(np.array([[1e3, 1e3], [0.0, 0.0], [0.0, 0.0]]))
    assert obs["saturated"].tolist() == [True, False, False]
    summary = sim.summary()
    assert summary["saturation_fraction"] == pytest.approx(2 / 6)


def test_bad_input_raises_and_leaves_the_simulation_usable():
    sim = hybridnav.Simulation(hybridnav.load_scenario(EXPERIMENT2, {"timing.duration_s": "0.2"}))
    sim.reset()
    with pytest.raises(ValueError, match=r"shape \(3, 2\).*got \(2, 2\)"):
        sim.step(np.zeros((2, 2)))
    with pytest.raises(ValueError, match=r"shape \(3, 2\).*got \(6,\)"):
        sim.step(np.zeros(6))
    with pytest.raises(ValueError, match="wheel_speeds: robot 2: the left wheel speed nan is not finite"):
        sim.step([[0, 0], [math.nan, 0], [0, 0]])
    with pytest.raises(ValueError, match="not finite"):
        sim.step_unicycle([0, 0, math.inf], [0, 0, 0])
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
        sim.step(np.zeros((3, 2)))
    with pytest.raises(hybridnav.SimulationEnded):
        sim.controller_command()
    assert sim.summary()["status"] == "ok"
    assert sim.reset()["tick"] == 0  # usable again
    sim.close()
    assert sim.closed
    with pytest.raises(hybridnav.SimulationClosed):
        sim.step(np.zeros((3, 2)))


def test_snapshot_draws_the_current_state(tmp_path):
    sim = hybridnav.Simulation(hybridnav.load_scenario(EXPERIMENT2, {"timing.duration_s": "1"}))
    sim.reset()
    for _ in range(10):
        sim.step(sim.controller_command())
    path = sim.snapshot(tmp_path / "pics" / "now.png", size=(320, 200))
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    assert (width, height) == (320, 200)


def test_a_hypothetical_observation_far_away_changes_nothing():
    # Before: the field overflowed at 1e200 and the run failed (RunFailed) although obs is only a question.
    sim = hybridnav.Simulation(hybridnav.load_scenario(EXPERIMENT2, {"timing.duration_s": "1"}))
    obs = sim.reset()
    far = dict(obs, measured_positions=np.full((3, 2), 1e200))
    with pytest.raises(ValueError, match=r"robot 1: the x position 1e\+200 m is beyond the limit"):
        sim.controller_command(far)
    assert sim.summary()["status"] == "ok"
    assert sim.step(sim.controller_command())["tick"] == 1
