# expect: 9:16: snapshots.times_s[2]: time 12.0 s lies outside the run [0, 10.0] s
version: 1
robots:
  - {x_m: 0, y_m: 0, theta_rad: 0}
patrol: [{robots: [1], polynomials: ["x - 1", "y"]}]
timing:
  duration_s: 10
snapshots:
  times_s: [5, 12]
