# expect: 4:11: robots[1].x_m: expected a number, got 'left'
version: 1
robots:
  - {x_m: left, y_m: 0, theta_rad: 0}
patrol: [{robots: [1], polynomials: ["x - 1", "y"]}]
