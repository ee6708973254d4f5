# expect: 4:56: robots[1].collision_radius_m: must be positive, got -0.1
version: 1
robots:
  - {x_m: 0, y_m: 0, theta_rad: 0, collision_radius_m: -0.1}
patrol: [{robots: [1], polynomials: ["x - 1", "y"]}]
