# Written from docs/scenarios.md: two groups of 3 robots patrol two circles, default settings.
version: 1
name: two_circles6
description: "two groups of three robots patrol two circles side by side, default controller settings"
robot_defaults: {collision_radius_m: 0.1}
robots:
  - {x_m: -0.7, y_m: 0.2, theta_rad: 0}
  - {x_m: -0.5, y_m: -0.2, theta_rad: 0}
  - {x_m: -0.9, y_m: -0.1, theta_rad: 0}
  - {x_m: 0.7, y_m: 0.2, theta_rad: 0}
  - {x_m: 0.5, y_m: -0.2, theta_rad: 0}
  - {x_m: 0.9, y_m: -0.1, theta_rad: 0}
patrol:
  - {robots: [1, 2, 3], polynomials: ["(x + 0.75)^2 + y^2 - 0.25"]}
  - {robots: [4, 5, 6], polynomials: ["(x - 0.75)^2 + y^2 - 0.25"]}
timing: {duration_s: 120}
