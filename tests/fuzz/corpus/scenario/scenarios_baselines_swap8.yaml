# Antipodal swap of 8 GRITSbots: robot i starts on a circle of radius 0.7 m and must reach the
# opposite point, so that every path crosses the centre at once. The start is jittered by up to
# 1 cm (a perfectly symmetric swap deadlocks the barrier certificates and ORCA alike: the
# crossing of equal robots at equal speeds has no preferred side).
# P's stay 0.2 m apart for every controller: collision_radius_m 0.1 (pair threshold 0.2 m), the
# barrier certificate's safety radius 0.2 m, ORCA's radius = the collision radius.
# Targets are points: p = (x_i - a_i, y_i - b_i), so f_b = -(x_i - goal_i) and g is empty.
version: 1
name: swap8
description: "Baseline comparison: antipodal swap of 8 robots through the centre"
seed: 1
arena: {x_min_m: -1.6, x_max_m: 1.6, y_min_m: -1.0, y_max_m: 1.0}
robot_defaults:
  collision_radius_m: 0.1
  lookahead_m: 0.1
robots:
  - {x_m: 0.704, y_m: -0.006, theta_rad: pi}
  - {x_m: 0.488, y_m: 0.503, theta_rad: 5*pi/4}
  - {x_m: 0.009, y_m: 0.697, theta_rad: 3*pi/2}
  - {x_m: -0.497, y_m: 0.502, theta_rad: 7*pi/4}
  - {x_m: -0.694, y_m: -0.008, theta_rad: 0}
  - {x_m: -0.504, y_m: -0.493, theta_rad: pi/4}
  - {x_m: 0.003, y_m: -0.704, theta_rad: pi/2}
  - {x_m: 0.490, y_m: -0.486, theta_rad: 3*pi/4}
patrol:
  - {robots: [1], polynomials: ["x + 0.7", "y"]}
  - {robots: [2], polynomials: ["x + 0.495", "y + 0.495"]}
  - {robots: [3], polynomials: ["x", "y + 0.7"]}
  - {robots: [4], polynomials: ["x - 0.495", "y + 0.495"]}
  - {robots: [5], polynomials: ["x - 0.7", "y"]}
  - {robots: [6], polynomials: ["x - 0.495", "y - 0.495"]}
  - {robots: [7], polynomials: ["x", "y - 0.7"]}
  - {robots: [8], polynomials: ["x + 0.495", "y - 0.495"]}
obstacles:
  - {name: east, boundary: "x - 1.4", free_side: initial}
  - {name: west, boundary: "x + 1.4", free_side: initial}
  - {name: south, boundary: "y + 0.9", free_side: initial}
  - {name: north, boundary: "y - 0.9", free_side: initial}
controller:
  type: hybrid
  barrier_certificate: {safety_radius_m: 0.2}
timing:
  duration_s: 90
  output_period_s: 0.1
kinematic:
  model: unicycle
snapshots:
  times_s: [0, 10, 20, 45, 90]
metrics:
  convergence_v_tolerance: 1.0e-4
