# A triangle of three GRITSbots passing a disc obstacle: the leader (robot 1) must reach the point
# (1.1, 0) from (-0.9, 0); robots 2 and 3 keep 0.4 m from the leader and from each other (a rigid
# triangle, free to rotate). A disc of radius 0.15 m stands at (0, 0.05), just off the straight
# line, so the formation must bend around it.
# The controller's boundary is the disc enlarged by the robots' collision radius (0.1 m):
# x^2 + (y - 0.05)^2 - 0.25^2. P's stay 0.2 m apart (collision_radius_m 0.1; barrier
# certificate 0.2 m).
version: 1
name: formation_disc
description: "Baseline comparison: a rigid triangle of 3 robots passing a disc obstacle"
seed: 1
arena: {x_min_m: -1.6, x_max_m: 1.6, y_min_m: -1.0, y_max_m: 1.0}
robot_defaults:
  collision_radius_m: 0.1
  lookahead_m: 0.1
robots:
  - {x_m: -0.9, y_m: 0.0, theta_rad: 0}
  - {x_m: -1.25, y_m: 0.2, theta_rad: 0}
  - {x_m: -1.25, y_m: -0.2, theta_rad: 0}
patrol:
  - {robots: [1], polynomials: ["x - 1.1", "y"]}
formation:
  - "(x1 - x2)^2 + (y1 - y2)^2 - 4/25"
  - "(x1 - x3)^2 + (y1 - y3)^2 - 4/25"
  - "(x2 - x3)^2 + (y2 - y3)^2 - 4/25"
obstacles:
  - name: disc
    boundary: "x^2 + (y - 0.05)^2 - 0.0625"
    free_side: initial
    geometry: {type: disc, center_m: [0, 0.05], radius_m: 0.15}
  - {name: east, boundary: "x - 1.5", free_side: initial}
  - {name: west, boundary: "x + 1.5", free_side: initial}
  - {name: south, boundary: "y + 0.9", free_side: initial}
  - {name: north, boundary: "y - 0.9", free_side: initial}
controller:
  type: hybrid
  gamma1: {min: 1.0e-3, max: 1.0e3, initial: 1, weight: 1, target: 0}
  gamma2: {min: 1.0e-3, max: 1.0e3, initial: 1.0e-2, weight: 1, target: 0}
  barrier_certificate: {safety_radius_m: 0.2}
timing:
  duration_s: 120
  output_period_s: 0.1
kinematic:
  model: unicycle
snapshots:
  times_s: [0, 10, 20, 40, 120]
