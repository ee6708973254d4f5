# expect: 4:3: robots: expected a list, got a map
version: 1
robots:
  x_m: 0
  y_m: 0
patrol: [{robots: [1], polynomials: ["x - 1"]}]
