# Experiment 3 of Cen Cheng et al. (2023), Section 5: the control law of Example 3 on
# Robotarium GRITSbots, through the feedback linearization (26) with L = 0.1 m and the uniform
# scaling F = min{1, vmax / (2 max|v_i|), wmax / (2 max|w_i|)} of Section 5.
# Initial poses as printed (positions of the point P, headings in rad).
# All other data and the choices they force are those of example3.yaml (see its comments).
version: 1
name: experiment3
description: "Paper Experiment 3: Example 3 on GRITSbots (L = 0.1 m, uniform scaling)"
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
  model: unicycle
snapshots:
  times_s: [0, 10, 20, 30, 40, 50, 400]
