# expect: 7:24: patrol[1].polynomials[1]: unknown variable 'z' (known: x, y)
version: 1
robots:
  - {x_m: 0, y_m: 0, theta_rad: 0}
patrol:
  - robots: [1]
    polynomials: ["x + z^2 - 1"]
