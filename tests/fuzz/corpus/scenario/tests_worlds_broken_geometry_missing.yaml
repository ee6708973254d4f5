# expect: 6:46: obstacles[1].geometry: a disc needs 'radius_m'
version: 1
robots:
  - {x_m: 0, y_m: 0, theta_rad: 0}
obstacles:
  - {boundary: "x^2 + y^2 - 0.04", geometry: {type: disc, center_m: [0.5, 0]}}
patrol: [{robots: [1], polynomials: ["x - 1", "y"]}]
