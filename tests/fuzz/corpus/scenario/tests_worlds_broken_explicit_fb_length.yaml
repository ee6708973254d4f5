# expect: 8:10: controller.explicit.f_b: expected 2 entries (2 per robot), got 1
version: 1
robots:
  - {x_m: 0, y_m: 0, theta_rad: 0}
patrol: [{robots: [1], polynomials: ["x - 1"]}]
controller:
  explicit:
    f_b: ["1 - x1"]
    g: [["y1"], ["0"]]
    Lambda: [["1"]]
