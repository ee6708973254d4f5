# expect: 6:31: formation[1]: exponent must be a non-negative integer
version: 1
robots:
  - {x_m: 0, y_m: 0, theta_rad: 0}
  - {x_m: 1, y_m: 0, theta_rad: 0}
formation: ['(x1 - x2)^2 + y1^-2']
