# Four GRITSbots patrolling one ellipse, x^2 / 0.8^2 + y^2 / 0.5^2 = 1, written as
# 25/16 x^2 + 4 y^2 - 1 = 0, in the same direction. They start bunched near the curve's east
# end (two inside, two outside), so they must merge onto the curve, spread along it and keep
# moving without meeting.
# chi_mode unit_speed: each robot moves along the curve at the same rate whatever |g| is there,
# so that robots on one curve do not queue up and freeze the field (NOTES.md).
# P's stay 0.2 m apart for every controller (collision_radius_m 0.1; barrier certificate 0.2 m).
version: 1
name: ellipse4
description: "Baseline comparison: 4 robots patrolling one ellipse"
seed: 1
arena: {x_min_m: -1.6, x_max_m: 1.6, y_min_m: -1.0, y_max_m: 1.0}
robot_defaults:
  collision_radius_m: 0.1
  lookahead_m: 0.1
robots:
  - {x_m: 0.55, y_m: 0.0, theta_rad: 0}
  - {x_m: 1.05, y_m: 0.05, theta_rad: pi}
  - {x_m: 0.6, y_m: 0.35, theta_rad: 3*pi/2}
  - {x_m: 1.0, y_m: -0.3, theta_rad: pi/2}
patrol:
  - robots: [1, 2, 3, 4]
    polynomials: ["25/16*x^2 + 4*y^2 - 1"]
obstacles:
  - {name: east, boundary: "x - 1.4", free_side: initial}
  - {name: west, boundary: "x + 1.4", free_side: initial}
  - {name: south, boundary: "y + 0.9", free_side: initial}
  - {name: north, boundary: "y - 0.9", free_side: initial}
controller:
  type: hybrid
  gamma1: {min: 1.0e-3, max: 1.0e3, initial: 1, weight: 1, target: 0}
  gamma2: {min: 1.0e-3, max: 1.0e3, initial: 1.0e-2, weight: 1, target: 0}
  chi:
    - {min: -1.0e3, max: 1.0e3, initial: 1, weight: 1, target: 1}
  chi_mode: unit_speed
  barrier_certificate: {safety_radius_m: 0.2}
timing:
  duration_s: 120
  output_period_s: 0.1
kinematic:
  model: unicycle
snapshots:
  times_s: [0, 10, 30, 60, 120]
