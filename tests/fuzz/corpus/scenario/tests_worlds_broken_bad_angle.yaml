# expect: 4:33: robots[1].theta_rad: expected an angle in radians
version: 1
robots:
  - {x_m: 0, y_m: 0, theta_rad: pie/2}
patrol: [{robots: [1], polynomials: ["x - 1", "y"]}]
