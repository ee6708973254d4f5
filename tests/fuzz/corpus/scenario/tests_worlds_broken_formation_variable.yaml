# expect: 6:29: formation[1]: unknown variable 'x3' (known: x1, y1, x2, y2)
version: 1
robots:
  - {x_m: 0, y_m: 0, theta_rad: 0}
  - {x_m: 1, y_m: 0, theta_rad: 0}
formation: ["(x1 - x2)^2 + (x3 - y2)^2 - 1"]
