# expect: 7:11: controller.gamma1: initial 5000.0 lies outside [min, max] = [0.001, 1000.0]
version: 1
robots:
  - {x_m: 0, y_m: 0, theta_rad: 0}
patrol: [{robots: [1], polynomials: ["x - 1", "y"]}]
controller:
  gamma1: {min: 0.001, max: 1000, initial: 5000}
