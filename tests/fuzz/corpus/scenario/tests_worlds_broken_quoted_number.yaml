# expect: 7:7: controller.mu: expected a number, got the string '0.01'
version: 1
robots:
  - {x_m: 0, y_m: 0, theta_rad: 0}
patrol: [{robots: [1], polynomials: ["x - 1", "y"]}]
controller:
  mu: "0.01"
