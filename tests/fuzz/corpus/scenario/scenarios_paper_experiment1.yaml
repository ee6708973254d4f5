# Experiment 1 of Cen Cheng et al. (2023), Section 5: the control law of Example 1 on
# Robotarium GRITSbots, through the feedback linearization (26) with L = 0.1 m and the uniform
# scaling F = min{1, vmax / (2 max|v_i|), wmax / (2 max|w_i|)} of Section 5.
# Initial poses as printed (positions of the point P, headings in rad).
# All other data and the choices they force are those of example1.yaml (see its comments).
version: 1
name: experiment1
description: "Paper Experiment 1: Example 1 on GRITSbots (L = 0.1 m, uniform scaling)"
seed: 1
arena: {x_min_m: -1.6, x_max_m: 1.6, y_min_m: -1.0, y_max_m: 1.0}
robot_defaults:
  collision_radius_m: 0.15
  lookahead_m: 0.1
robots:
  - {x_m: -1.2, y_m: 0.0, theta_rad: 0}
  - {x_m: -0.4, y_m: 0.0, theta_rad: pi/2}
  - {x_m: 0.4, y_m: 0.0, theta_rad: pi}
  - {x_m: 1.2, y_m: 0.0, theta_rad: 3*pi/2}
patrol:
  - {robots: [1], polynomials: ["x + 1", "y + 0.5"]}
  - {robots: [2], polynomials: ["x - 1", "y - 0.5"]}
  - {robots: [3], polynomials: ["x + 1", "y - 0.5"]}
  - {robots: [4], polynomials: ["x - 1", "y + 0.5"]}
obstacles:
  - {name: s1, boundary: "x - 1.4", free_side: initial}
  - {name: s2, boundary: "x + 1.4", free_side: initial}
  - {name: s3, boundary: "y + 0.8", free_side: initial}
  - {name: s4, boundary: "y - 0.8", free_side: initial}
controller:
  mu: 0.01
  gamma1: {min: 1.0e-3, max: 1.0e3, initial: 1, weight: 1, target: 0}    # Pi = kappa1^2 + kappa2^2
  gamma2: {min: 1.0e-3, max: 1.0e3, initial: 0.5, weight: 1, target: 0}
  b_min: initial
timing:
  duration_s: 1200
  output_period_s: 0.5
kinematic:
  model: unicycle
snapshots:
  times_s: [0, 100, 500, 1000, 1200]
