# expect: 6:19: robots[1].y_m: expected a number, got 'up'
# expect: 9:3: timing.duraton_s: unknown key 'duraton_s' (did you mean 'duration_s'?)
# expect: 10:23: noise.pose_sigma_m: must not be negative, got -0.01
version: 1
robots:
  - {x_m: 0, y_m: up, theta_rad: 0}
patrol: [{robots: [1], polynomials: ["x - 1", "y"]}]
timing:
  duraton_s: 10
noise: {pose_sigma_m: -0.01}
