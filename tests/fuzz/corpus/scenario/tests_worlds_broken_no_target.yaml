# expect: 2:1: the scenario gives neither 'patrol' nor 'formation' polynomials
version: 1
robots:
  - {x_m: 0, y_m: 0, theta_rad: 0}
