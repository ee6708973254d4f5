# expect: 5:23: patrol[1].robots[2]: expected a robot number from 1 to 1, got '3'
version: 1
robots:
  - {x_m: 0, y_m: 0, theta_rad: 0}
patrol: [{robots: [1, 3], polynomials: ["x - 1", "y"]}]
