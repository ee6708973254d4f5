# Example 1 of Cen Cheng et al., "Path planning in formation and collision avoidance for
# multi-agent systems", Nonlinear Analysis: Hybrid Systems 47 (2023), Section 4:
# four robots steered to four target points inside [-1.4, 1.4] x [-0.8, 0.8].
# Choices forced by the printed text (see ../shared/paper/NOTES.md and docs/paper-reproduction.md):
# - "size r_i = 0.3" is read as a diameter: the pair threshold r_i + r_j is 0.3, so the
#   collision radius of each robot is 0.15 (NOTES 5).
# - The workspace polynomials (27) are oriented from the initial state ("free_side: initial"),
#   because x - 1.4 and y - 0.8 are negative inside the workspace (NOTES 4).
# - g = 0, so k = (gamma1, gamma2) and there is no chi.
# - The closed form of Algorithm 1 with W = I gives the paper's f_b = -p and Lambda = I_8 exactly.
# - b_min in rho (24) is b at the initial state (NOTES 3 and 6; "b_min: target" is the literal
#   reading, b at the target point, and is also available).
# - The initial state is mirror-symmetric about x = 0 (robots 2 and 3 meet head-on); the exact flow
#   reaches a saddle. This file keeps the paper's data; the tests break the symmetry with a
#   documented offset (docs/paper-reproduction.md).
version: 1
name: example1
description: "Paper Example 1: four robots to four target points (kinematic reference)"
seed: 1
arena: {x_min_m: -1.6, x_max_m: 1.6, y_min_m: -1.0, y_max_m: 1.0}
robot_defaults:
  collision_radius_m: 0.15
  lookahead_m: 0.1
robots:
  - {x_m: -1.2, y_m: 0.0, theta_rad: 0}
  - {x_m: -0.4, y_m: 0.0, theta_rad: 0}
  - {x_m: 0.4, y_m: 0.0, theta_rad: 0}
  - {x_m: 1.2, y_m: 0.0, theta_rad: 0}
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
  duration_s: 2000
  output_period_s: 0.5
kinematic:
  model: point
snapshots:
  times_s: [0, 100, 500, 1000, 2000]
