# Written from docs/scenarios.md: Example 2's curve and walls with the default controller settings.
version: 1
name: quartic3
description: "3 robots patrol x^4 - x^2 + y^2 = 1/100 inside walls, default controller settings"
robots:
  - {x_m: -0.5, y_m: 0.5, theta_rad: 0}
  - {x_m: 0.0, y_m: 0.5, theta_rad: 0}
  - {x_m: 0.5, y_m: 0.5, theta_rad: 0}
patrol:
  - {robots: all, polynomials: ["x^4 - x^2 + y^2 - 1/100"]}
obstacles:
  - {name: east, boundary: "x - 1.4"}
  - {name: west, boundary: "x + 1.4"}
  - {name: south, boundary: "y + 0.8"}
  - {name: north, boundary: "y - 0.8"}
timing: {duration_s: 120}
