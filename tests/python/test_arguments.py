"""Every argument of the module is checked before it reaches a run: a bad value raises a clear error
naming the argument (and the robot, from 1), and the run goes on as if the call had not been made."""
import math
import os
import pathlib
import warnings

import numpy as np
import pytest

import hybridnav
from conftest import EXPERIMENT2

SHORT = {"timing.duration_s": "1"}
# Obstacle s1 moved to |x| = 1 with a field that overflows beyond it: the hybrid controller
# returns a non-finite velocity for a robot past x = 1 (a real failure inside the run).
OVERFLOWING = {"timing.duration_s": "10", "obstacles[1].boundary": "1e300*x^32 - 1e300"}
MODES = ["physics", "kinematic"]


def simulation(overrides=SHORT, mode="physics"):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a kinematic Simulation says it samples
        sim = hybridnav.Simulation(hybridnav.load_scenario(EXPERIMENT2, overrides), mode=mode)
    sim.reset()
    return sim


def records(sim):
    """What a call must not change: the logged rows, the events, the summary (less the wall time)."""
    summary = sim.summary()
    for key in ("wall_time_s", "real_time_factor"):
        summary.pop(key)
    traj = {k: v.copy() for k, v in sim.trajectory().items()}
    return summary, traj, list(sim.events()["kind"]), sim.tick


def assert_same_records(a, b):
    assert a[0] == b[0] and a[2] == b[2] and a[3] == b[3]
    assert a[1].keys() == b[1].keys()
    for k in a[1]:
        np.testing.assert_array_equal(a[1][k], b[1][k], err_msg=k)


def assert_runs_on(sim):
    """The next valid steps work and the run is fine."""
    tick = sim.tick
    for _ in range(3):
        obs = sim.step(sim.controller_command())
    assert obs["tick"] == tick + 3
    assert sim.summary()["status"] == "ok"
    for column, values in sim.trajectory().items():
        assert np.all(np.isfinite(values)), column


# ---- values of a command ------------------------------------------------------------------------

BAD_COMMANDS = [
    # (call, arguments, message)
    ("step_single_integrator", ([[0, 0], [0, 0], [1e308, 0]],), r"^u: robot 3: the x velocity 1e\+308 m/s is beyond the limit of \+-100 m/s$"),
    ("step_single_integrator", ([[0, 0], [0, -101], [0, 0]],), r"^u: robot 2: the y velocity -101 m/s is beyond the limit"),
    ("step_single_integrator", ([[0, math.nan], [0, 0], [0, 0]],), r"^u: robot 1: the y velocity nan is not finite$"),
    ("step", ([[0, 0], [1e308, 0], [0, 0]],), r"^wheel_speeds: robot 2: the left wheel speed 1e\+308 rad/s is beyond the limit of \+-10000 rad/s$"),
    ("step", ([[0, 0], [0, 0], [0, -math.inf]],), r"^wheel_speeds: robot 3: the right wheel speed -inf is not finite$"),
    ("step", ([[0, 0], [math.nan, 0], [0, 0]],), r"^wheel_speeds: robot 2: the left wheel speed nan is not finite$"),
    ("step_unicycle", ([0, 1e308, 0], [0, 0, 0]), r"^v: robot 2: the value 1e\+308 m/s is beyond the limit of \+-100 m/s$"),
    ("step_unicycle", ([0, 0, 0], [0, 0, 2e4]), r"^omega: robot 3: the value 20000 rad/s is beyond the limit of \+-10000 rad/s$"),
    ("step_unicycle", ([math.inf, 0, 0], [0, 0, 0]), r"^v: robot 1: the value inf is not finite$"),
]


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("method, arguments, message", BAD_COMMANDS)
def test_a_bad_command_is_refused_and_the_run_goes_on(mode, method, arguments, message):
    sim = simulation(mode=mode)
    sim.step(sim.controller_command())
    before = records(sim)
    with pytest.raises(ValueError, match=message):
        getattr(sim, method)(*arguments)
    assert_same_records(before, records(sim))
    assert_runs_on(sim)


@pytest.mark.parametrize("mode", MODES)
def test_the_limits_themselves_are_accepted(mode):
    sim = simulation(mode=mode)
    sim.step(np.full((3, 2), 1e4))  # saturates in physics
    sim.step_unicycle(np.full(3, -100.0), np.full(3, 1e4))
    sim.step_single_integrator(np.full((3, 2), 100.0))
    assert sim.tick == 3 and sim.summary()["status"] == "ok"


def test_one_huge_velocity_no_longer_poisons_a_kinematic_simulation():
    # Before: every later call raised "refusing to write a non-finite number to a run file" while
    # summary() said ok.
    sim = simulation(mode="kinematic")
    with pytest.raises(ValueError, match="u: robot 1"):
        sim.step_single_integrator(np.full((3, 2), 1e308))
    assert sim.tick == 0
    assert_runs_on(sim)


@pytest.mark.parametrize("value, error, message", [
    (np.zeros((3, 2)) + 1j, TypeError, "complex"),
    (np.zeros((3, 2), dtype=complex), TypeError, "complex"),  # a zero imaginary part too
    ([[1j, 0], [0, 0], [0, 0]], TypeError, "complex"),
    ([[1, 0], [0, 0], [0, complex(1, 0)]], TypeError, "complex"),
    (np.zeros((3, 2), dtype=bool), TypeError, "dtype bool"),
    ([["1", "2"]] * 3, TypeError, "dtype <U1"),
    ([["a", "b"]] * 3, TypeError, "numbers"),
    ([[1, 2], [3]], TypeError, "wheel_speeds must be an array of numbers"),
    ([[10 ** 400, 0], [0, 0], [0, 0]], TypeError, "real numbers"),
])
def test_arrays_that_are_not_real_numbers_are_refused(value, error, message):
    sim = simulation()
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no ComplexWarning either: refused before any cast
        with pytest.raises(error, match=message):
            sim.step(value)
    assert sim.tick == 0
    assert_runs_on(sim)


def test_arrays_of_any_real_dtype_are_accepted():
    sim = simulation()
    for value in (np.zeros((3, 2), dtype=np.int8), np.zeros((3, 2), dtype=np.float32), [[0, 0]] * 3,
                  np.zeros((2, 3)).T, [[np.float64(0.5), 1], [0, 0], [0, 0]]):
        sim.step(value)
    assert sim.tick == 5


# ---- controller_command at a hypothetical observation -------------------------------------------

@pytest.mark.parametrize("mode", MODES)
def test_controller_command_refuses_a_bad_observation_and_changes_nothing(mode):
    sim = simulation(mode=mode)
    obs = sim.step(sim.controller_command())
    before = records(sim)
    far = obs["measured_positions"].copy()
    far[1, 0] = 1e308
    with pytest.raises(ValueError, match=r'^obs\["measured_positions"\]: robot 2: the x position 1e\+308 m is beyond the limit of \+-1e\+06 m$'):
        sim.controller_command(dict(obs, measured_positions=far))
    with pytest.raises(ValueError, match=r'^obs\["measured_headings"\]: robot 3: the heading nan is not finite$'):
        sim.controller_command(dict(obs, measured_headings=np.array([0, 0, math.nan])))
    with pytest.raises(TypeError, match="complex"):
        sim.controller_command(dict(obs, measured_positions=obs["measured_positions"] + 0j))
    with pytest.raises(KeyError, match="measured_headings"):
        sim.controller_command({"measured_positions": obs["measured_positions"]})
    with pytest.raises(TypeError, match="observation dict"):
        sim.controller_command(5)
    assert_same_records(before, records(sim))
    assert_runs_on(sim)


@pytest.mark.parametrize("mode", MODES)
def test_controller_command_where_the_controller_fails_changes_nothing(mode):
    twin, sim = simulation(OVERFLOWING, mode), simulation(OVERFLOWING, mode)
    sim.step(sim.controller_command())
    twin.step(twin.controller_command())
    obs = sim.observation()
    before = records(sim)
    past = obs["measured_positions"].copy()
    past[2, 0] = 1.2  # beyond the moved obstacle: the field overflows there
    with pytest.raises(ValueError, match=r"non-finite velocity at t = .* at the given observation \(the run is unchanged\)"):
        sim.controller_command(dict(obs, measured_positions=past))
    # A successful hypothetical decision is also forgotten once the current one is asked for.
    sim.controller_command(dict(obs, measured_positions=obs["measured_positions"] + 0.1))
    assert_same_records(before, records(sim))
    for _ in range(5):
        sim.step(sim.controller_command())
        twin.step(twin.controller_command())
    assert_same_records(records(twin), records(sim))
    assert sim.summary()["status"] == "ok"


@pytest.mark.parametrize("mode", MODES)
def test_a_failure_inside_the_run_raises_run_failed_until_reset(mode, tmp_path):
    sim = simulation(OVERFLOWING, mode)
    push = np.array([[0, 0], [0, 0], [0.2, 0]])  # robot 3 drives in +x, past x = 1
    with pytest.raises(hybridnav.RunFailed, match="the hybrid controller returned a non-finite velocity at t = "):
        for _ in range(200):
            sim.controller_command()
            sim.step_single_integrator(push)
    assert sim.observation()["positions"][2, 0] > 1.0
    # Every later command says the same, and the records say the run failed.
    later = [lambda: sim.step(np.zeros((3, 2))), lambda: sim.step_unicycle(np.zeros(3), np.zeros(3)),
             lambda: sim.step_single_integrator(push), sim.controller_command,
             lambda: sim.controller_command(sim.observation())]
    for call in later:
        with pytest.raises(hybridnav.RunFailed, match=r"failed earlier \(the hybrid controller returned a non-finite"):
            call()
    summary = sim.summary()
    assert summary["status"] == "failed" and "non-finite velocity" in summary["error"]
    assert sim.events()["kind"][-1] == "failed"
    assert len(sim.trajectory()["t_s"]) > 0
    assert pathlib.Path(sim.snapshot(tmp_path / "failed.png")).exists()  # the records stay readable
    assert sim.reset()["tick"] == 0
    assert_runs_on(sim)


# ---- paths ----------------------------------------------------------------------------------------

def test_a_path_with_a_nul_is_refused_everywhere(tmp_path):
    bad = str(EXPERIMENT2) + "\0junk"
    message = r"contains a NUL character \(\\0\) at byte %d; a file name cannot hold one" % len(str(EXPERIMENT2))
    for call in (lambda: hybridnav.load_scenario(bad), lambda: hybridnav.validate(bad), lambda: hybridnav.run(bad),
                 lambda: hybridnav.Simulation(bad), lambda: hybridnav.load_scenario(os.fsencode(bad))):
        with pytest.raises(ValueError, match="^(path|scenario) " + message):
            call()
    s = hybridnav.load_scenario(EXPERIMENT2, {"timing.duration_s": "0.1"})
    with pytest.raises(ValueError, match="^out " + r"contains a NUL"):
        hybridnav.run(s, out=str(tmp_path / "run") + "\0x")
    sim = simulation()
    with pytest.raises(ValueError, match="^path contains a NUL"):
        sim.snapshot(str(tmp_path / "a.png") + "\0.png")
    assert list(tmp_path.iterdir()) == []  # nothing written under the cut name


def test_bytes_and_pathlike_paths_are_file_names(tmp_path):
    for path in (os.fsencode(str(EXPERIMENT2)), pathlib.Path(EXPERIMENT2), str(EXPERIMENT2)):
        s = hybridnav.load_scenario(path)
        assert s.path == str(EXPERIMENT2)  # the bytes decoded as os.fsdecode does, not "b'...'"
    sim = simulation()
    written = sim.snapshot(os.fsencode(str(tmp_path / "a.png")))
    assert written == str(tmp_path / "a.png") and (tmp_path / "a.png").exists()


@pytest.mark.parametrize("path, message", [
    (b"/tmp/\xff.yaml", r"^path is not a UTF-8 file name: a lone surrogate \(U\+DCFF\) at index 5"),
    ("/tmp/\udcff.yaml", r"^path is not a UTF-8 file name: a lone surrogate \(U\+DCFF\) at index 5"),
    ("/tmp/\ud800.yaml", r"^path is not a UTF-8 file name: a lone surrogate \(U\+D800\) at index 5"),
    ("", r"^path is empty$"),
])
def test_a_path_that_is_not_utf8_text_is_refused(path, message):
    with pytest.raises(ValueError, match=message):
        hybridnav.load_scenario(path)


def test_a_path_of_another_type_is_a_type_error():
    with pytest.raises(TypeError, match=r"^path must be a path \(str, bytes or os.PathLike\), got int$"):
        hybridnav.load_scenario(5)
    with pytest.raises(TypeError, match="scenario must be a hybridnav.Scenario or a path"):
        hybridnav.run(5)


# ---- numbers and text -----------------------------------------------------------------------------

@pytest.mark.parametrize("limit, error, message", [
    (math.nan, ValueError, r"^time_limit_s must be a finite number >= 0 \(0: no limit\), got nan$"),
    (-1, ValueError, r"^time_limit_s must be a finite number >= 0 \(0: no limit\), got -1$"),
    (math.inf, ValueError, r"got inf$"),
    (10 ** 400, ValueError, "an integer too large"),
    (1 + 0j, TypeError, "real number, got a complex one"),
    (np.complex128(1), TypeError, "complex"),
    (True, TypeError, "got a bool"),
    ("5", TypeError, "got str"),
])
def test_run_refuses_a_time_limit_as_the_cli_does(limit, error, message):
    s = hybridnav.load_scenario(EXPERIMENT2, {"timing.duration_s": "0.1"})
    with pytest.raises(error, match=message):
        hybridnav.run(s, time_limit_s=limit)


def test_run_takes_a_time_limit_of_zero_or_more():
    s = hybridnav.load_scenario(EXPERIMENT2, {"timing.duration_s": "0.1"})
    for limit in (0, 0.0, 60, np.float32(60)):
        assert hybridnav.run(s, time_limit_s=limit)["ok"]


@pytest.mark.parametrize("seed, error, message", [
    (-1, ValueError, r"^seed must be an integer from 0 to 18446744073709551615, got -1$"),
    (2 ** 64, ValueError, "got 18446744073709551616"),
    (1.5, TypeError, "got float"),
    (True, TypeError, "got bool"),
    ("3", TypeError, "got str"),
])
def test_a_bad_seed_is_refused(seed, error, message):
    with pytest.raises(error, match=message):
        hybridnav.Simulation(EXPERIMENT2, seed=seed)


def test_a_seed_may_be_any_integer_type():
    a = hybridnav.Simulation(EXPERIMENT2, seed=np.uint64(7)).reset()
    b = hybridnav.Simulation(EXPERIMENT2, seed=7).reset()
    np.testing.assert_array_equal(a["measured_positions"], b["measured_positions"])


@pytest.mark.parametrize("size, error, message", [
    ((0, 100), ValueError, r"^size\[0\] \(width\) must be an integer from 1 to 16384, got 0$"),
    ((100, 20000), ValueError, r"^size\[1\] \(height\) must be an integer from 1 to 16384, got 20000$"),
    ((100.5, 100), TypeError, "got float"),
    ((100,), TypeError, r"size must be \(width, height\)"),
    ("ab", TypeError, r"size must be \(width, height\)"),
])
def test_a_bad_snapshot_size_is_refused(size, error, message, tmp_path):
    sim = simulation()
    with pytest.raises(error, match=message):
        sim.snapshot(tmp_path / "a.png", size=size)
    assert not (tmp_path / "a.png").exists()


@pytest.mark.parametrize("overrides, error, message", [
    ({"timing.duration_s": math.nan}, ValueError, r'^overrides\["timing.duration_s"\] must be a finite number, got nan$'),
    ({"timing.duration_s": -math.inf}, ValueError, "got -inf"),
    ({"timing.duration_s": "1\0"}, ValueError, r'^overrides\["timing.duration_s"\] contains a NUL character'),
    ({"timing.duration_s": "\ud800"}, ValueError, r'^overrides\["timing.duration_s"\] is not valid text: a lone surrogate \(U\+D800\) at index 0'),
    ({"\udcff": "1"}, ValueError, r"^an overrides key is not valid text: a lone surrogate \(U\+DCFF\)"),
    ({"timing.duration_s": 1j}, TypeError, "must be YAML text"),
])
def test_a_bad_override_is_refused(overrides, error, message):
    with pytest.raises(error, match=message):
        hybridnav.load_scenario(EXPERIMENT2, overrides)


def test_force_is_a_bool(tmp_path):
    s = hybridnav.load_scenario(EXPERIMENT2, {"timing.duration_s": "0.1"})
    for force in (1, None, "yes", math.nan):
        with pytest.raises(TypeError, match="^force must be True or False, got "):
            hybridnav.run(s, out=tmp_path / "run", force=force)
    assert not (tmp_path / "run").exists()
    assert hybridnav.run(s, out=tmp_path / "run", force=np.bool_(True))["ok"]


def test_numpy_scalars_are_override_values():
    s = hybridnav.load_scenario(EXPERIMENT2, {"timing.duration_s": np.float32(2.5), "seed": np.uint64(2 ** 63 + 1)})
    assert s.duration_s == 2.5 and s.seed == 2 ** 63 + 1
    with pytest.raises(ValueError, match=r'overrides\["timing.duration_s"\] must be a finite number, got nan'):
        hybridnav.load_scenario(EXPERIMENT2, {"timing.duration_s": np.float32("nan")})
    with pytest.raises(TypeError, match="complex"):
        hybridnav.load_scenario(EXPERIMENT2, {"timing.duration_s": np.complex64(1)})


def test_a_bad_mode_is_refused():
    with pytest.raises(ValueError, match=r"^mode is not valid text: a lone surrogate"):
        hybridnav.Simulation(EXPERIMENT2, mode="physics\ud800")
    with pytest.raises(TypeError, match="^mode must be a str, got int$"):
        hybridnav.run(EXPERIMENT2, mode=1)
