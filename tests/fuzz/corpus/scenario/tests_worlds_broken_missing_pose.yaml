# expect: 4:5: robots[1]: missing required key 'theta_rad'
version: 1
robots:
  - {x_m: 0, y_m: 0}
patrol:
  - {robots: [1], polynomials: ["x - 1", "y"]}
