#!/usr/bin/env python3
"""Example (b): a Robotarium-style go-to-goal controller, written in Python, driving the Bullet robots.

    PYTHONPATH=build/python python3 examples/python/b_go_to_goal.py --out /tmp/goals

Each robot's point P gets the single-integrator velocity u = k (goal - measured P), clipped at a
speed limit, with a simple pairwise repulsion when two robots come closer than a safety distance.
Simulation.step_single_integrator maps u to (v, omega) through the scenario's lookahead (the
Robotarium's si_to_uni mapping) and then to wheel speeds; the physics, the sensor noise and the
wheel saturation are those of `hybridnav run`. Writes a snapshot at the end and prints how far
each robot ended from its goal.
"""
import argparse
import pathlib

import numpy as np

import hybridnav

HERE = pathlib.Path(__file__).resolve().parent
DEFAULT_SCENARIO = HERE.parents[1] / "scenarios" / "paper" / "experiment2.yaml"


def go_to_goal(positions, goals, gain=0.8, max_speed=0.08, safety_m=0.2):
    """Single-integrator velocities (N, 2) in m/s: to the goals, clipped, pushed apart when close."""
    u = gain * (goals - positions)
    for i in range(len(positions)):
        for j in range(len(positions)):
            d = positions[i] - positions[j]
            r = np.hypot(*d)
            if i != j and 0 < r < safety_m:
                u[i] += 0.5 * max_speed * (safety_m - r) / safety_m * d / r
    speed = np.linalg.norm(u, axis=1, keepdims=True)
    return u * np.minimum(1.0, max_speed / np.maximum(speed, 1e-12))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=str(DEFAULT_SCENARIO))
    parser.add_argument("--duration", type=float, default=15.0, help="simulated seconds")
    parser.add_argument("--out", default="go_to_goal", help="folder for the snapshot")
    args = parser.parse_args()

    scenario = hybridnav.load_scenario(
        args.scenario,
        {"timing.duration_s": str(args.duration), "snapshots.times_s": "[]", "noise.pose_sigma_m": "0.002"})
    n = scenario.robot_count
    # Goals on a circle of 0.5 m, each robot going to the opposite side of where it starts.
    angles = np.linspace(0, 2 * np.pi, n, endpoint=False) + np.pi / n
    goals = 0.5 * np.stack([np.cos(angles), np.sin(angles)], axis=1)

    sim = hybridnav.Simulation(scenario, seed=1)
    obs = sim.reset()
    while not obs["finished"]:
        u = go_to_goal(obs["measured_positions"], goals)
        obs = sim.step_single_integrator(u)
    out = pathlib.Path(args.out)
    picture = sim.snapshot(out / "final.png")
    errors = np.linalg.norm(obs["positions"] - goals, axis=1)
    summary = sim.summary()
    print(f"{picture}: t = {obs['t_s']:.2f} s, distance to goal per robot (m): {np.round(errors, 3).tolist()}, "
          f"robot-robot contacts {summary['contacts_robot_robot']}")
    np.savetxt(out / "final_errors.txt", errors, header="distance of each robot's P from its goal (m)")


if __name__ == "__main__":
    main()
