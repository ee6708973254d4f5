# expect: 4:1: YAML syntax
version: 1
robots: [{x_m: 0, y_m: 0, theta_rad: 0}
patrol: [{robots: [1], polynomials: ["x - 1", "y"]}]
