# expect: 2:10: version: unsupported schema version 2 (this hybridnav reads version 1)
version: 2
robots:
  - {x_m: 0, y_m: 0, theta_rad: 0}
patrol: [{robots: [1], polynomials: ["x - 1", "y"]}]
