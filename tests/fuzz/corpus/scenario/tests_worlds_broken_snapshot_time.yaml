# expect: 9:16: snapshots.times_s[2]: time -2.0 s is negative
version: 1
robots:
  - {x_m: 0, y_m: 0, theta_rad: 0}
patrol: [{robots: [1], polynomials: ["x - 1", "y"]}]
timing:
  duration_s: 10
snapshots:
  times_s: [5, -2]
