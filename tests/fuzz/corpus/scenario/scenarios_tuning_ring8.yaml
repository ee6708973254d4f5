# Written from docs/scenarios.md: 8 robots patrol one ellipse around two discs, default settings.
version: 1
name: ring8
description: "8 robots patrol an ellipse around two discs, default controller settings"
robot_defaults: {collision_radius_m: 0.1}
robots:
  - {x_m: 0.0, y_m: 0.1, theta_rad: 0}
  - {x_m: 0.4, y_m: 0.1, theta_rad: 0}
  - {x_m: 0.8, y_m: 0.1, theta_rad: 0}
  - {x_m: -0.4, y_m: 0.1, theta_rad: 0}
  - {x_m: -0.8, y_m: 0.1, theta_rad: 0}
  - {x_m: 0.2, y_m: -0.1, theta_rad: 0}
  - {x_m: -0.2, y_m: -0.1, theta_rad: 0}
  - {x_m: 0.6, y_m: -0.1, theta_rad: 0}
patrol:
  - {robots: all, polynomials: ["x^2/1.44 + y^2/0.49 - 1"]}
obstacles:
  - {name: left, boundary: "(x + 0.5)^2 + (y - 0.45)^2 - 0.01"}
  - {name: right, boundary: "(x - 0.5)^2 + (y + 0.45)^2 - 0.01"}
timing: {duration_s: 120}
