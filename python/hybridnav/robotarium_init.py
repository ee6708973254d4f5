"""hybridnav's own versions of the pieces the Robotarium's initialization drive uses (rps V2's
generate_initial_poses, generate_random_poses, create_pose_controller_hybrid, create_at_pose and
create_uni_barrier_certificate), so that hybridnav.robotarium works without rps installed.

The random draws are those of rps (Python's ``random`` for the charger slots, numpy's global
generator for the rest, in the same order), so a script seeded alike sees the same numbers. The
barrier's QP is solved here by an accelerated projected gradient on its dual, not by cvxopt; its
solution is the QP's to about 1e-6 m/s, where rps stops cvxopt at a relative tolerance of 1e-2.
"""

import math
import random

import numpy as np


def charger_poses(n, width, height):
    """rps's start slots: 11 x positions on the two long sides, facing inward; n drawn with
    random.sample (3 x n: x m, y m, theta rad)."""
    slots = []
    for x in np.linspace(-width / 2, width / 2, 11, endpoint=True):
        for y in (-height / 2, height / 2):
            slots.append([x, y, np.pi / 2 if y < 0 else -np.pi / 2])
    return np.array(random.sample(slots, n)).T


def random_poses(n, spacing=0.5, width=3.0, height=1.8):
    """n poses uniform in a width x height rectangle about the origin, pairwise at least spacing
    apart (rejection sampling with numpy's global generator, as rps); 3 x n."""
    assert isinstance(n, int) and n > 0, "N must be a positive integer."
    assert spacing > 0, "spacing must be positive."
    assert width > 0 and height > 0, "width and height must be positive."
    most = int(np.floor((width * height) / (spacing ** 2)))
    assert n <= most, (f"Cannot fit {n} poses with spacing {spacing:.2f} m into a {width:.2f} x {height:.2f} m area. "
                       f"Approximate maximum: {most}.")
    points = []
    for _ in range(10000):
        if len(points) == n:
            break
        c = np.array([(np.random.rand() - 0.5) * width, (np.random.rand() - 0.5) * height])
        if not points or np.all(np.linalg.norm(np.array(points) - c, axis=1) >= spacing):
            points.append(c)
    assert len(points) == n, (f"Could not place {n} poses with spacing {spacing:.2f} m after 10000 attempts. "
                              "Try reducing N or Spacing.")
    poses = np.zeros((3, n))
    poses[:2, :] = np.array(points).T
    poses[2, :] = np.random.rand(n) * 2 * np.pi - np.pi
    return poses


def wrap(angle):
    """The angle in (-pi, pi] (rad)."""
    return np.arctan2(np.sin(angle), np.cos(angle))


def at_pose(position_error=0.05, rotation_error=0.2):
    """f(states, poses) -> (all arrived, per-robot bool array): within position_error m and
    rotation_error rad."""
    def check(states, poses):
        near = np.linalg.norm(states[:2, :] - poses[:2, :], axis=0) <= position_error
        aligned = np.abs(wrap(states[2, :] - poses[2, :])) <= rotation_error
        done = near & aligned
        return bool(np.all(done)), done
    return check


def si_to_unicycle(dxi, states, gain=1.0, angular_limit=np.pi):
    """World-frame velocities (2 x N, m/s) to (v m/s, omega rad/s): v along the heading, omega
    turning toward dxi, at most angular_limit."""
    c, s = np.cos(states[2, :]), np.sin(states[2, :])
    along = c * dxi[0, :] + s * dxi[1, :]
    w = angular_limit * np.arctan2(-s * dxi[0, :] + c * dxi[1, :], along) / (np.pi / 2)
    return np.vstack([gain * along, w])


def pose_controller(linear_gain=0.8, angular_limit=np.pi, speed_limit=0.15, position_error=0.03,
                    position_epsilon=0.01, rotation_error=0.05):
    """The two-phase pose controller (approach, then turn in place); f(states, poses) -> 2 x N."""
    memory = {"approach": np.array([])}

    def control(states, poses):
        n = states.shape[1]
        if memory["approach"].shape[0] != n:
            memory["approach"] = np.ones(n)
        approach = memory["approach"]
        dxu = np.zeros((2, n))
        for i in range(n):
            to_goal = poses[:2, i] - states[:2, i]
            dist = np.linalg.norm(to_goal)
            turn = float(wrap(poses[2, i] - states[2, i]))
            if approach[i] and dist > position_error - position_epsilon:
                if dist > speed_limit:
                    to_goal = speed_limit * to_goal / dist
                dxu[:, i] = si_to_unicycle(to_goal.reshape(2, 1), states[:, i].reshape(3, 1), linear_gain,
                                           angular_limit)[:, 0]
            elif abs(turn) > rotation_error:
                approach[i] = 1 if dist > position_error else 0
                dxu[:, i] = [0.0, 2 * turn]
        return dxu

    return control


def _project(v_hat, A, b, iterations=400):
    """argmin |v - v_hat|^2 subject to A v <= b, by FISTA on the dual; the last iterate when it
    does not converge."""
    if A.shape[0] == 0 or np.all(A @ v_hat <= b):
        return v_hat
    L = np.linalg.norm(A, 2) ** 2
    lam = np.zeros(A.shape[0])
    y, t = lam, 1.0
    for _ in range(iterations):
        v = v_hat - A.T @ y
        new = np.maximum(0.0, y + (A @ v - b) / L)
        t_next = (1 + math.sqrt(1 + 4 * t * t)) / 2
        y = new + (t - 1) / t_next * (new - lam)
        if np.max(np.abs(new - lam)) < 1e-12:
            lam = new
            break
        lam, t = new, t_next
    return v_hat - A.T @ lam


def uni_barrier(barrier_gain=100.0, safety_radius=0.15, projection_distance=0.05, speed_limit=0.2):
    """Unicycle collision avoidance through the single-integrator barrier certificate at the point
    projection_distance ahead: f(dxu, states) -> dxu (2 x N)."""
    d = projection_distance
    radius = safety_radius + 2 * d
    # The octagon inscribed in |u| <= speed_limit.
    angles = np.arange(8) * np.pi / 4
    octagon = np.vstack([np.cos(angles), np.sin(angles)]).T
    octagon_b = speed_limit * np.cos(np.pi / 8)

    def certify(dxu, states):
        n = dxu.shape[1]
        if n < 2:
            return dxu
        c, s = np.cos(states[2, :]), np.sin(states[2, :])
        p = states[:2, :] + d * np.vstack([c, s])
        u = np.vstack([c * dxu[0, :] - d * s * dxu[1, :], s * dxu[0, :] + d * c * dxu[1, :]])
        rows, rhs = [], []
        for i in range(n - 1):
            for j in range(i + 1, n):
                diff = p[:, i] - p[:, j]
                row = np.zeros(2 * n)
                row[2 * i:2 * i + 2] = -2 * diff
                row[2 * j:2 * j + 2] = 2 * diff
                rows.append(row)
                rhs.append(barrier_gain * (diff @ diff - radius ** 2) ** 3)
        for i in range(n):
            block = np.zeros((8, 2 * n))
            block[:, 2 * i:2 * i + 2] = octagon
            rows.extend(block)
            rhs.extend([octagon_b] * 8)
        v = _project(u.reshape(-1, order="F"), np.array(rows), np.array(rhs)).reshape(2, n, order="F")
        return np.vstack([c * v[0, :] + s * v[1, :], (-s * v[0, :] + c * v[1, :]) / d])

    return certify
