# expect: 8:3: controller.mu: duplicate key 'mu' (first written at line 7)
version: 1
robots:
  - {x_m: 0, y_m: 0, theta_rad: 0}
patrol: [{robots: [1], polynomials: ["x - 1", "y"]}]
controller:
  mu: 0.01
  mu: 0.02
