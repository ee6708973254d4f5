# Written from docs/scenarios.md: Example 3's leader and followers with the default controller settings.
version: 1
name: leader3
description: "a leader on a circle, two followers 0.5 m from it, default controller settings"
robots:
  - {x_m: -1.0, y_m: -0.6, theta_rad: 0}
  - {x_m: -0.5, y_m: 0.0, theta_rad: pi/2}
  - {x_m: -1.0, y_m: 0.6, theta_rad: 0}
patrol:
  - {robots: [1], polynomials: ["x^2 + y^2 - 1/8"]}
formation:
  - "(x1 - x2)^2 + (y1 - y2)^2 - 1/4"
  - "(x1 - x3)^2 + (y1 - y3)^2 - 1/4"
obstacles:
  - {name: right, boundary: "x - 1.4"}
timing: {duration_s: 120}
