# expect: 6:28: obstacles[1].boundary: unexpected ')'
version: 1
robots:
  - {x_m: 0, y_m: 0, theta_rad: 0}
obstacles:
  - boundary: (x - 1)^2 + y)^2 - 0.04
patrol: [{robots: [1], polynomials: ["x - 1", "y"]}]
