#!/usr/bin/env python3
"""Simulator time per step of a Robotarium script: rps's Robotarium.step against hybridnav.robotarium's
in each mode, and hybridnav's physics mode against the Simulation.step_unicycle calls inside it.

    MPLBACKEND=Agg PYTHONPATH=build/python python3 bench/robotarium_step.py [--steps 300] [--repeats 3]

The script is rps's consensus example (examples/consensus/consensus.py: a cycle graph, the
single-integrator-to-unicycle mapping of rps.utilities), written out here so that N can be 3 and 20
and only step() is timed: the script's own controller (and any cvxopt) is outside the clock. Every
simulator runs in this process, in the same rounds, from the same initial poses
(skip_initialization=True, sim_in_real_time=False, no figure). rps comes from HYBRIDNAV_RPS_DIR or
../shared/robotarium_python_simulator. The best of REPEATS rounds is kept (the machine is shared);
CPU time is the process's. "Simulation" is the time of the Simulation.step_unicycle calls inside the
physics-mode steps (the same ticks and commands), so physics/Simulation is the facade's own cost.
"""
import argparse
import os
import pathlib
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
RPS_DIR = pathlib.Path(os.environ.get("HYBRIDNAV_RPS_DIR", ROOT.parent / "shared" / "robotarium_python_simulator"))


def consensus(make, n, steps):
    """Runs the consensus loop for steps steps on make(); returns (wall, CPU) seconds spent in step()."""
    from rps.utilities.graph import cycleGL, topological_neighbors
    from rps.utilities.transformations import create_si_to_uni_mapping

    np.random.seed(1)
    angles = np.linspace(0, 2 * np.pi, n, endpoint=False)
    start = np.vstack([0.8 * np.cos(angles), 0.8 * np.sin(angles), angles + np.pi / 2])
    r = make(number_of_robots=n, show_figure=False, sim_in_real_time=False, initial_conditions=start,
             skip_initialization=True)
    L = cycleGL(n)
    si_to_uni, uni_to_si = create_si_to_uni_mapping()
    wall = cpu = 0.0
    for _ in range(steps):
        x = r.get_poses()
        xi = uni_to_si(x)
        dxi = np.zeros((2, n))
        for i in range(n):
            for j in topological_neighbors(L, i):
                dxi[:, i] += xi[:, j] - xi[:, i]
        r.set_velocities(np.arange(n), si_to_uni(dxi, x))
        w, c = time.perf_counter(), time.process_time()
        r.step()
        wall += time.perf_counter() - w
        cpu += time.process_time() - c
    return wall, cpu, r


class TimedSimulation:
    """The facade's Simulation with the time spent in its step_unicycle counted."""

    def __init__(self, sim):
        self.sim, self.wall, self.cpu = sim, 0.0, 0.0

    def step_unicycle(self, v, w):
        t, c = time.perf_counter(), time.process_time()
        obs = self.sim.step_unicycle(v, w)
        self.wall += time.perf_counter() - t
        self.cpu += time.process_time() - c
        return obs

    def __getattr__(self, name):
        return getattr(self.sim, name)


def physics_with_inner(n, steps):
    """The facade in physics mode; also the time of the Simulation.step_unicycle calls inside its
    steps (the same ticks, the same commands)."""
    from hybridnav import robotarium

    timed = []

    def make(**kw):
        r = robotarium.Robotarium(mode="physics", **kw)
        r._sim = TimedSimulation(r._sim)
        timed.append(r._sim)
        return r
    wall, cpu, r = consensus(make, n, steps)
    return (wall, cpu), (timed[0].wall, timed[0].cpu)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    if not (RPS_DIR / "rps" / "robotarium.py").exists():
        sys.exit(f"rps not found at {RPS_DIR} (set HYBRIDNAV_RPS_DIR)")
    sys.path.insert(0, str(RPS_DIR))
    import rps.robotarium
    from hybridnav import robotarium

    def facade(mode):
        return lambda **kw: robotarium.Robotarium(mode=mode, **kw)

    runs = {
        "rps": lambda n: consensus(rps.robotarium.Robotarium, n, args.steps),
        "robotarium": lambda n: consensus(facade("robotarium"), n, args.steps),
        "kinematic": lambda n: consensus(facade("kinematic"), n, args.steps),
    }
    print(f"microseconds per step (best of {args.repeats} rounds of {args.steps} steps; wall / CPU)")
    columns = list(runs) + ["physics", "Simulation"]
    print(f"{'N':>3} " + " ".join(f"{k:>17}" for k in columns) + "   rps/robotarium  physics/Simulation")
    for n in (3, 20):
        best = {k: (float("inf"), float("inf")) for k in columns}

        def keep(k, wall, cpu):
            best[k] = (min(best[k][0], wall / args.steps * 1e6), min(best[k][1], cpu / args.steps * 1e6))
        for _ in range(args.repeats):
            for k, f in runs.items():
                wall, cpu, _ = f(n)
                keep(k, wall, cpu)
            outer, inner = physics_with_inner(n, args.steps)
            keep("physics", *outer)
            keep("Simulation", *inner)
        cells = " ".join(f"{best[k][0]:8.1f} /{best[k][1]:7.1f}" for k in columns)
        speedup = best["rps"][1] / best["robotarium"][1]
        ratio = best["physics"][1] / best["Simulation"][1]
        print(f"{n:>3} {cells}   {speedup:14.1f}x {ratio:18.2f}x")


if __name__ == "__main__":
    main()
