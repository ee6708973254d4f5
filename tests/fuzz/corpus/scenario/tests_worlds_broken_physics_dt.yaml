# expect: 8:17: timing.physics_dt_s: 0.002 s does not divide control_period_s 0.033 s a whole number of times
version: 1
robots:
  - {x_m: 0, y_m: 0, theta_rad: 0}
patrol: [{robots: [1], polynomials: ["x - 1", "y"]}]
timing:
  control_period_s: 0.033
  physics_dt_s: 0.002
