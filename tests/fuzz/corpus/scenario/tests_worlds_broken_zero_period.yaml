# expect: 7:21: timing.control_period_s: must be positive, got 0.0
version: 1
robots:
  - {x_m: 0, y_m: 0, theta_rad: 0}
patrol: [{robots: [1], polynomials: ["x - 1", "y"]}]
timing:
  control_period_s: 0
