# Antipodal swap of 4 GRITSbots, as a Robotarium script would write it: robot i starts on a circle
# of radius 0.7 m facing the centre and must reach the opposite point. The start is jittered by a
# few millimetres (an exactly symmetric swap has no preferred side). The look-ahead is small, so
# that P and rps's pose (the axle midpoint) nearly coincide; the Robotarium pipelines act at the
# axle midpoint whatever it is. tests/python/test_rps_equivalence.py runs this file beside rps.
version: 1
name: swap4
description: "Baseline comparison: antipodal swap of 4 robots through the centre (the rps equivalence case)"
seed: 1
arena: {x_min_m: -1.6, x_max_m: 1.6, y_min_m: -1.0, y_max_m: 1.0}
robot_defaults:
  collision_radius_m: 0.06
  lookahead_m: 0.01
robots:
  - {x_m: 0.702, y_m: 0.003, theta_rad: pi}
  - {x_m: -0.004, y_m: 0.699, theta_rad: 3*pi/2}
  - {x_m: -0.701, y_m: -0.002, theta_rad: 0}
  - {x_m: 0.003, y_m: -0.703, theta_rad: pi/2}
patrol:
  - {robots: [1], polynomials: ["x + 0.7", "y"]}
  - {robots: [2], polynomials: ["x", "y + 0.7"]}
  - {robots: [3], polynomials: ["x - 0.7", "y"]}
  - {robots: [4], polynomials: ["x", "y - 0.7"]}
controller:
  type: barrier_certificate
  task_gain: 0.8
  barrier_certificate: {pipeline: robotarium}
timing:
  duration_s: 30
kinematic:
  model: unicycle
  integrator: robotarium
