# Experiment 2 of Cen Cheng et al. (2023), Section 5: the control law of Example 2 on
# Robotarium GRITSbots, through the feedback linearization (26) with L = 0.1 m and the uniform
# scaling F = min{1, vmax / (2 max|v_i|), wmax / (2 max|w_i|)} of Section 5.
# Initial poses as printed (positions of the point P, headings in rad).
# All other data and the choices they force are those of example2.yaml (see its comments).
version: 1
name: experiment2
description: "Paper Experiment 2: Example 2 on GRITSbots (L = 0.1 m, uniform scaling)"
seed: 1
arena: {x_min_m: -1.6, x_max_m: 1.6, y_min_m: -1.0, y_max_m: 1.0}
robot_defaults:
  collision_radius_m: 0.15
  lookahead_m: 0.1
robots:
  - {x_m: -0.5, y_m: 0.5, theta_rad: pi}
  - {x_m: 0.0, y_m: 0.5, theta_rad: pi/2}
  - {x_m: 0.5, y_m: 0.5, theta_rad: 3*pi/2}
patrol:
  - robots: [1, 2, 3]
    polynomials: ["x^4 - x^2 + y^2 - 1/100"]
obstacles:
  - {name: s1, boundary: "x - 1.4", free_side: initial}
  - {name: s2, boundary: "x + 1.4", free_side: initial}
  - {name: s3, boundary: "y + 0.8", free_side: initial}
  - {name: s4, boundary: "y - 0.8", free_side: initial}
controller:
  mu: 0.01
  # Pi = kappa1^2 + kappa2^2 + (kappa3 - 1)^2 + (kappa4 - 1)^2 + (kappa5 - 1)^2
  gamma1: {min: 1.0e3, max: 1.0e6, initial: 1.0e3, weight: 1, target: 0}
  gamma2: {min: 1.0e-3, max: 1.0e3, initial: 1.0e-2, weight: 1, target: 0}
  chi:
    - {min: -1.0e3, max: 1.0e3, initial: 1, weight: 1, target: 1}
  b_min: initial
  explicit:
    f_b:
      - "-x1^7 + 3/2*x1^5 - y1^2*x1^3 - 49/100*x1^3 + 1/4*y1^2*x1 - 1/200*x1"
      - "-1/2*y1^3 + 1/4*x1^2*y1 + 1/200*y1"
      - "-x2^7 + 3/2*x2^5 - y2^2*x2^3 - 49/100*x2^3 + 1/4*y2^2*x2 - 1/200*x2"
      - "-1/2*y2^3 + 1/4*x2^2*y2 + 1/200*y2"
      - "-x3^7 + 3/2*x3^5 - y3^2*x3^3 - 49/100*x3^3 + 1/4*y3^2*x3 - 1/200*x3"
      - "-1/2*y3^3 + 1/4*x3^2*y3 + 1/200*y3"
    g:
      - ["0", "0", "y1"]
      - ["0", "0", "x1 - 2*x1^3"]
      - ["0", "y2", "0"]
      - ["0", "x2 - 2*x2^3", "0"]
      - ["y3", "0", "0"]
      - ["x3 - 2*x3^3", "0", "0"]
    Lambda:
      - ["x1^2*(1 - 2*x1^2)^2 + y1^2", "0", "0"]
      - ["0", "x2^2*(1 - 2*x2^2)^2 + y2^2", "0"]
      - ["0", "0", "x3^2*(1 - 2*x3^2)^2 + y3^2"]
timing:
  duration_s: 120
  output_period_s: 0.1
kinematic:
  model: unicycle
snapshots:
  times_s: [0, 10, 20, 30, 60, 120]
