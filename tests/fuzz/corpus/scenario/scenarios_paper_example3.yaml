# Example 3 of Cen Cheng et al. (2023), Section 4: robot 1 (the leader) patrols the circle
# x^2 + y^2 = 1/8 while robots 2 and 3 keep a distance of 0.5 from it.
# Choices forced by the printed text (../shared/paper/NOTES.md, docs/paper-reproduction.md):
# - "size r_i = 0.3" is a diameter: pair threshold 0.3, collision radius 0.15 (NOTES 5); with 0.6
#   the target formation (followers 0.5 from the leader) would itself be a collision.
# - The workspace polynomials (27) are oriented from the initial state (NOTES 4).
# - f_b, g and Lambda are the printed ones, given explicitly and checked exactly
#   (J f_b + Lambda p == 0, J g == 0). Lambda = J W J^T with W = 1/4 [[1,1,1],[1,2,1],[1,1,2]] (x) I_2.
#   Column 1 of g rotates robot 3 about the leader, column 2 robot 2, column 3 turns the whole team
#   about the origin.
# - A bounds gamma1 and gamma2 as printed; chi is boxed in [-1e3, 1e3] (A must be compact).
# - b_min is b at the initial state (NOTES 6).
version: 1
name: example3
description: "Paper Example 3: leader on x^2 + y^2 = 1/8, followers at 0.5 (kinematic reference)"
seed: 1
arena: {x_min_m: -1.6, x_max_m: 1.6, y_min_m: -1.0, y_max_m: 1.0}
robot_defaults:
  collision_radius_m: 0.15
  lookahead_m: 0.1
robots:
  - {x_m: -1.0, y_m: -0.6, theta_rad: 0}
  - {x_m: -0.5, y_m: 0.0, theta_rad: 0}
  - {x_m: -1.0, y_m: 0.6, theta_rad: 0}
patrol:
  - {robots: [1], polynomials: ["x^2 + y^2 - 1/8"]}
formation:
  - "(x1 - x2)^2 + (y1 - y2)^2 - 1/4"
  - "(x1 - x3)^2 + (y1 - y3)^2 - 1/4"
obstacles:
  - {name: s1, boundary: "x - 1.4", free_side: initial}
  - {name: s2, boundary: "x + 1.4", free_side: initial}
  - {name: s3, boundary: "y + 0.8", free_side: initial}
  - {name: s4, boundary: "y - 0.8", free_side: initial}
controller:
  mu: 0.01
  # Pi = kappa1^2 + kappa2^2 + kappa3^2 + kappa4^2 + (kappa5 - 1)^2
  gamma1: {min: 1.0e-3, max: 1.0e3, initial: 1.0e3, weight: 1, target: 0}
  gamma2: {min: 1.0e-3, max: 1.0e3, initial: 1.0e-3, weight: 1, target: 0}
  chi:
    - {min: -1.0e3, max: 1.0e3, initial: 0, weight: 1, target: 0}
    - {min: -1.0e3, max: 1.0e3, initial: 0, weight: 1, target: 0}
    - {min: -1.0e3, max: 1.0e3, initial: 1, weight: 1, target: 1}
  b_min: initial
  explicit:
    f_b:
      - "-1/2*x1^3 - y1^2*x1 + 1/16*x1"
      - "1/16*y1 - 1/2*y1^3"
      - "-1/2*x2^3 + 3/2*x1*x2^2 - 3/2*x1^2*x2 - y1^2*x2 - y2^2*x2 + 2*y1*y2*x2 + 1/8*x2 + x1*y2^2 - 1/16*x1 - 2*x1*y1*y2"
      - "-1/2*y2^3 + 3/2*y1*y2^2 - 3/2*y1^2*y2 + 1/8*y2 - 1/16*y1"
      - "-1/2*x3^3 + 3/2*x1*x3^2 - 3/2*x1^2*x3 - y1^2*x3 - y3^2*x3 + 2*y1*y3*x3 + 1/8*x3 + x1*y3^2 - 1/16*x1 - 2*x1*y1*y3"
      - "-1/2*y3^3 + 3/2*y1*y3^2 - 3/2*y1^2*y3 + 1/8*y3 - 1/16*y1"
    g:
      - ["0", "0", "y1"]
      - ["0", "0", "-x1"]
      - ["0", "y1 - y2", "y2"]
      - ["0", "x2 - x1", "-x2"]
      - ["y1 - y3", "0", "y3"]
      - ["x3 - x1", "0", "-x3"]
    Lambda:
      - ["x1^2 + y1^2", "0", "0"]
      - ["0", "(x1 - x2)^2 + (y1 - y2)^2", "0"]
      - ["0", "0", "(x1 - x3)^2 + (y1 - y3)^2"]
timing:
  duration_s: 400
  output_period_s: 0.1
kinematic:
  model: point
snapshots:
  times_s: [0, 10, 20, 30, 40, 50, 400]
