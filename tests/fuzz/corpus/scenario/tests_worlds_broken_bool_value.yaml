# expect: 3:29: arena.walls: expected true or false, got 'maybe'
version: 1
arena: {x_min_m: -1, walls: maybe}
robots:
  - {x_m: 0, y_m: 0, theta_rad: 0}
patrol: [{robots: [1], polynomials: ["x - 1", "y"]}]
