"""The Robotarium pipelines against the Robotarium simulator itself (rps V2, run side by side).

hybridnav runs the scenario in kinematic mode with kinematic.integrator: robotarium and
controller.barrier_certificate.pipeline: robotarium (or robotarium_unicycle); rps runs its own
barrier example loop (create_si_position_controller, create_si_barrier_certificate_with_boundary or
create_uni_barrier_certificate_with_boundary, create_si_to_uni_dynamics, Robotarium.step) from the
same poses to the same goals. rps's pose is hybridnav's axle midpoint, P - lookahead (cos, sin).
Every tick's poses must agree within 1e-6 m.

rps solves its QP with cvxopt at reltol = feastol = 1e-2 (barrier_certificates.py), which leaves
its own answer up to ~1e-3 m/s from the QP's optimum (on swap4 its trajectory is 0.25 mm from the
exact QP's after 10 ticks, up to 23 mm during the crossing). The test tightens cvxopt's tolerances (reltol = feastol = 1e-9, abstol =
1e-11; at 1e-10 cvxopt fails on swap8) after importing rps, so that it compares the pipelines and not cvxopt's stopping rule.

rps comes from ../shared/robotarium_python_simulator (or HYBRIDNAV_RPS_DIR); without it, or
without cvxopt, the tests skip and say why.
"""
import os
import pathlib
import re
import sys
import warnings

import numpy as np
import pytest

import hybridnav
from conftest import SOURCE_DIR, cli_run, read_csv

RPS_DIR = pathlib.Path(os.environ.get("HYBRIDNAV_RPS_DIR", SOURCE_DIR.parent / "shared" / "robotarium_python_simulator"))
TOLERANCE_M = 1e-6
DURATION_S = 20.0  # 607 ticks: the swaps cross the centre (the barrier active) and arrive


def rps_modules():
    if not (RPS_DIR / "rps" / "robotarium.py").is_file():
        pytest.skip(f"the Robotarium simulator rps is not at {RPS_DIR} (set HYBRIDNAV_RPS_DIR)")
    try:
        import cvxopt  # noqa: F401
        import matplotlib  # noqa: F401
    except ImportError as e:
        pytest.skip(f"rps needs {e.name} (Debian python3-cvxopt, python3-matplotlib)")
    os.environ.setdefault("MPLBACKEND", "Agg")
    if str(RPS_DIR) not in sys.path:
        sys.path.insert(0, str(RPS_DIR))
    import rps.robotarium as robotarium
    import rps.utilities.barrier_certificates as barriers
    import rps.utilities.controllers as controllers
    import rps.utilities.transformations as transformations
    from cvxopt import solvers

    solvers.options.update(reltol=1e-9, feastol=1e-9, abstol=1e-11, maxiters=200)
    return robotarium, barriers, controllers, transformations


def point_goals(scenario_path):
    """The goals of point targets written as 'x + a', 'y - b' (one patrol entry per robot)."""
    goals = []
    for line in pathlib.Path(scenario_path).read_text().splitlines():
        m = re.search(r'polynomials: \["([^"]*)", "([^"]*)"\]', line)
        if not m:
            continue
        goal = []
        for text, var in zip(m.groups(), "xy"):
            t = re.fullmatch(rf"{var}(?: ([+-]) ([0-9.]+))?", text.strip())
            assert t, f"not a point target: {text}"
            goal.append(0.0 if t.group(1) is None else (-1.0 if t.group(1) == "+" else 1.0) * float(t.group(2)))
        goals.append(goal)
    return np.array(goals).T  # 2 x N


def hybridnav_axles(scenario, pipeline, overrides, tmp_path):
    """Every tick's rps poses (ticks x 3 x N) of the hybridnav run."""
    sets = [
        ("controller.type", "barrier_certificate"),
        ("controller.barrier_certificate.pipeline", pipeline),
        ("controller.task_gain", "0.8"),
        ("kinematic.model", "unicycle"),
        ("kinematic.integrator", "robotarium"),
        ("timing.duration_s", str(DURATION_S)),
        ("timing.output_period_s", "0.033"),
        *overrides,
    ]
    run = cli_run(scenario, tmp_path / pipeline, sets, mode="kinematic")
    t = read_csv(run / "trajectory.csv")
    lookahead = np.array(hybridnav.load_scenario(str(scenario)).lookahead_m)
    n = len(lookahead)
    x, y, th = (t[c].reshape(-1, n) for c in ("x_m", "y_m", "theta_rad"))
    return np.stack([x - lookahead * np.cos(th), y - lookahead * np.sin(th), th], axis=1)


def rps_poses(initial, goals, ticks, pipeline, safety_radius, gamma, projection=0.03):
    """rps's barrier example loop from the given poses: every tick's poses (ticks x 3 x N)."""
    robotarium, barriers, controllers, transformations = rps_modules()
    n = initial.shape[1]
    r = robotarium.Robotarium(number_of_robots=n, show_figure=False, initial_conditions=initial.copy(),
                              sim_in_real_time=False, skip_initialization=True)
    position = controllers.create_si_position_controller(x_velocity_gain=0.8, y_velocity_gain=0.8,
                                                         velocity_magnitude_limit=0.15)
    si_to_uni = transformations.create_si_to_uni_dynamics(linear_velocity_gain=1.0, angular_velocity_limit=np.pi)
    if pipeline == "robotarium":
        barrier = barriers.create_si_barrier_certificate_with_boundary(
            safety_radius=safety_radius, barrier_gain=gamma, magnitude_limit=0.2,
            boundary_points=np.array([-1.7, 1.7, -1.1, 1.1]))
    else:
        barrier = barriers.create_uni_barrier_certificate_with_boundary(
            safety_radius=safety_radius, barrier_gain=gamma, projection_distance=projection,
            velocity_magnitude_limit=0.2)
    poses = []
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a failed QP (rps warns and commands zero) fails the test
        for _ in range(ticks):
            x = r.get_poses()
            poses.append(x.copy())
            dxi = position(x[:2, :], goals)
            if pipeline == "robotarium":
                dxu = si_to_uni(barrier(dxi, x), x)
            else:
                dxu = barrier(si_to_uni(dxi, x), x)
            r.set_velocities(np.arange(n), dxu)
            r.step()
    return np.array(poses)


CASES = [
    # scenario, pipeline, hybridnav overrides, rps's safety radius and gain
    ("swap8.yaml", "robotarium", [], 0.2, 100.0),
    ("swap4.yaml", "robotarium", [], 0.15, 100.0),
    ("swap4.yaml", "robotarium_unicycle",
     [("controller.barrier_certificate.safety_radius_m", "0.12"), ("controller.barrier_certificate.gamma", "150")],
     0.12, 150.0),
]


@pytest.mark.parametrize("name,pipeline,overrides,radius,gamma", CASES, ids=[f"{c[0]}-{c[1]}" for c in CASES])
def test_the_robotarium_pipeline_reproduces_rps_at_every_tick(name, pipeline, overrides, radius, gamma, tmp_path):
    rps_modules()  # skip early when rps is absent
    scenario = SOURCE_DIR / "scenarios" / "baselines" / name
    ours = hybridnav_axles(scenario, pipeline, overrides, tmp_path)
    theirs = rps_poses(ours[0].copy(), point_goals(scenario), len(ours), pipeline, radius, gamma)
    assert theirs.shape == ours.shape
    gap = np.max(np.abs(ours[:, :2, :] - theirs[:, :2, :]), axis=(1, 2))
    worst = int(np.argmax(gap))
    assert gap[worst] <= TOLERANCE_M, f"tick {worst}: poses {gap[worst]:.3g} m apart"
    heading_gap = np.abs(np.angle(np.exp(1j * (ours[:, 2, :] - theirs[:, 2, :]))))
    assert heading_gap.max() <= TOLERANCE_M
    # The run is not trivial: every robot moved past the centre, where the barrier acts.
    travelled = np.linalg.norm(theirs[-1, :2, :] - theirs[0, :2, :], axis=0)
    assert travelled.min() > 0.5


def test_the_robotarium_integration_steps_as_rps_for_any_command():
    """Simulation(mode="kinematic") with kinematic.integrator: robotarium against Robotarium.step,
    with commands far beyond the wheel limit (thresholded): the same poses to round-off."""
    robotarium = rps_modules()[0]
    s = hybridnav.load_scenario(str(SOURCE_DIR / "scenarios" / "baselines" / "swap4.yaml"), {"timing.duration_s": "10"})
    sim = hybridnav.Simulation(s, mode="kinematic")
    obs = sim.reset()
    n = s.robot_count
    initial = np.vstack([obs["axles"].T, obs["headings"]])
    r = robotarium.Robotarium(number_of_robots=n, show_figure=False, initial_conditions=initial.copy(),
                              sim_in_real_time=False, skip_initialization=True)
    commands = np.random.default_rng(7)
    worst = 0.0
    ticks = 0
    while not obs["finished"]:
        x = r.get_poses()
        worst = max(worst, np.abs(obs["axles"].T - x[:2]).max(),
                    np.abs(np.angle(np.exp(1j * (obs["headings"] - x[2])))).max())
        v = commands.uniform(-0.4, 0.4, n)
        w = commands.uniform(-6.0, 6.0, n)
        r.set_velocities(np.arange(n), np.vstack([v, w]))
        r.step()
        obs = sim.step_unicycle(v, w)
        ticks += 1
    assert ticks == 304
    assert sim.summary()["kinematic_integrator"] == "robotarium"
    print(f"largest pose difference over {ticks} ticks: {worst:.3g}")
    assert worst <= 1e-12, f"{worst:.3g}"
    # rps counted commands beyond the wheel limit: the thresholding was exercised.
    assert r._errors.get("exceeded_actuator_limits", 0) > 0
