# expect: 6:50: obstacles[1].free_side: unknown value 'inside' (allowed: initial, positive, negative)
version: 1
robots:
  - {x_m: 0, y_m: 0, theta_rad: 0}
obstacles:
  - {name: wall, boundary: "x - 1.4", free_side: inside}
patrol: [{robots: [1], polynomials: ["x - 1", "y"]}]
