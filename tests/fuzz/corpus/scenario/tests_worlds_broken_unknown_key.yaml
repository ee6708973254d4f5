# expect: 13:3: controller.gama1: unknown key 'gama1' (did you mean 'gamma1'?)
version: 1
robots:
  - {x_m: 0, y_m: 0, theta_rad: 0}
  - {x_m: 1, y_m: 0, theta_rad: 0}
patrol:
  - robots: [1, 2]
    polynomials: ["x^2 + y^2 - 1"]
controller:
  mu: 0.01
  gamma1: {min: 0.001, max: 1000, initial: 1}
  gamma2: {min: 0.001, max: 1000, initial: 1}
  gama1: {min: 1}
