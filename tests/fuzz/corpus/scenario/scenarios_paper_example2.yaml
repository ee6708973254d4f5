# Example 2 of Cen Cheng et al. (2023), Section 4: three robots patrol the curve
# x^4 - x^2 + y^2 - 1/100 = 0 inside [-1.4, 1.4] x [-0.8, 0.8].
# Choices forced by the printed text (../shared/paper/NOTES.md, docs/paper-reproduction.md):
# - "size r_i = 0.3" is a diameter: pair threshold 0.3, collision radius 0.15 (NOTES 5); with 0.6
#   the initial state (neighbours 0.5 apart) would already be a collision.
# - The workspace polynomials (27) are oriented from the initial state (NOTES 4).
# - f_b, g and Lambda are the printed ones, given explicitly; the program checks
#   J f_b + Lambda p == 0 and J g == 0 exactly before using them. The printed g is garbled in its
#   rows 1-2; the consistent column (x1, y1 block) is (y1, x1 - 2 x1^3), placed in column 3
#   (NOTES 1). Lambda = J (I/4) J^T; the printed f_b is the closed form plus g c(x), c = -x_i y_i / 4.
# - A bounds only gamma1 and gamma2; chi is unbounded in the paper, here it is boxed in [-1e3, 1e3]
#   (A must be compact), which the jump map never reaches since Pi pulls chi to 1.
# - V contains collision configurations (all robots on one curve), so the literal b_min <= 0;
#   b_min is b at the initial state (NOTES 6).
version: 1
name: example2
description: "Paper Example 2: three robots patrol x^4 - x^2 + y^2 = 1/100 (kinematic reference)"
seed: 1
arena: {x_min_m: -1.6, x_max_m: 1.6, y_min_m: -1.0, y_max_m: 1.0}
robot_defaults:
  collision_radius_m: 0.15
  lookahead_m: 0.1
robots:
  - {x_m: -0.5, y_m: 0.5, theta_rad: 0}
  - {x_m: 0.0, y_m: 0.5, theta_rad: 0}
  - {x_m: 0.5, y_m: 0.5, theta_rad: 0}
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
  model: point
snapshots:
  times_s: [0, 10, 20, 30, 60, 120]
