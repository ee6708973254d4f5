# expect: 7:7: controller.mu: must lie strictly between 0 and 1, got 1.5
version: 1
robots:
  - {x_m: 0, y_m: 0, theta_rad: 0}
patrol: [{robots: [1], polynomials: ["x - 1", "y"]}]
controller:
  mu: 1.5
