# expect: 13:27: timing.physics_profile: unknown value 'fastest'
# expect: 15:18: ground.contact_model: unknown value 'coulomb2' (did you mean 'coulomb'?)
# expect: 16:29: ground.slip_stiffness_N_per_mps: must be positive, got -1.0
# expect: 18:23: noise.wheel_radius_sigma: must be at most 0.1 (a fraction of the nominal value), got 0.2
# expect: 19:22: noise.axle_length_sigma: expected a number, got the string '0.01'
# expect: 20:20: noise.push_rate_per_s: random pushes need their magnitude noise.push_impulse_Ns
# expect: 22:21: disturbances[1].robot: there is no robot 3 (the scenario has 2)
# expect: 23:11: disturbances[2].t_s: must not be negative, got -1.0
# expect: 23:37: disturbances[2].impulse_Ns: expected a list of two numbers
# expect: 24:24: disturbances[3].impulse_N: unknown key 'impulse_N' (did you mean 'impulse_Ns'?)
# expect: 24:5: disturbances[3]: missing required key 'impulse_Ns'
version: 1
timing: {physics_profile: fastest}
ground:
  contact_model: coulomb2
  slip_stiffness_N_per_mps: -1
noise:
  wheel_radius_sigma: 0.2
  axle_length_sigma: "0.01"
  push_rate_per_s: 0.5
disturbances:
  - {t_s: 1, robot: 3, impulse_Ns: [0.01, 0]}
  - {t_s: -1, robot: 1, impulse_Ns: 0.01}
  - {t_s: 2, robot: 2, impulse_N: [0, 0.01]}
robots:
  - {x_m: 0, y_m: 0, theta_rad: 0}
  - {x_m: 1, y_m: 0, theta_rad: 0}
patrol: [{robots: [1, 2], polynomials: ["x^2 + y^2 - 1"]}]
