# Written from docs/scenarios.md with only robots, targets and obstacles (issue 11): 5 robots
# patrol a circle of radius 0.6 m around a disc, robots 1 and 2 held 0.5 m apart. With the
# defaults it does not converge (Xi empty at almost every jump, V stays near 0.45); with
# --set controller.tuning=auto it converges and patrols (docs/controller.md).
version: 1
name: circle5
description: "5 robots patrol a circle of radius 0.6 m around a disc; robots 1 and 2 held 0.5 m apart"
robots:
  - {x_m: 1.0, y_m: 0.0, theta_rad: 0}
  - {x_m: 0.8, y_m: 0.6, theta_rad: 0}
  - {x_m: -0.9, y_m: 0.4, theta_rad: 0}
  - {x_m: -0.9, y_m: -0.4, theta_rad: 0}
  - {x_m: 0.6, y_m: -0.7, theta_rad: 0}
patrol:
  - {robots: all, polynomials: ["x^2 + y^2 - 0.36"]}
formation:
  - "(x1 - x2)^2 + (y1 - y2)^2 - 0.25"
obstacles:
  - {name: disc, boundary: "x^2 + y^2 - 0.04", geometry: {type: disc, center_m: [0, 0], radius_m: 0.1}}
timing: {duration_s: 60}
