#include "controller/boundary_shape.hpp"

#include <cmath>

namespace hybridnav::controller {

BoundaryShape classify_boundary(const Polynomial& s) {
  BoundaryShape shape;
  for (VarIndex v : s.variables()) {
    if (v > 1) return shape;
  }
  auto coef = [&](std::uint32_t ex, std::uint32_t ey) {
    const Monomial m = Monomial::variable(0, ex) * Monomial::variable(1, ey);
    const auto it = s.terms().find(m);
    return it == s.terms().end() ? 0.0 : to_double_nearest(it->second);
  };
  if (s.degree() == 1) {
    shape.kind = BoundaryShape::Kind::Line;
    shape.a = coef(1, 0);
    shape.b = coef(0, 1);
    shape.c = coef(0, 0);
    return shape;
  }
  if (s.degree() == 2) {
    const double xx = coef(2, 0);
    const double yy = coef(0, 2);
    const double xy = coef(1, 1);
    if (xy == 0.0 && xx == yy && xx != 0.0) {
      shape.kind = BoundaryShape::Kind::Circle;
      shape.alpha = xx;
      shape.cx = -coef(1, 0) / (2 * xx);
      shape.cy = -coef(0, 1) / (2 * xx);
      const double r2 = shape.cx * shape.cx + shape.cy * shape.cy - coef(0, 0) / xx;
      if (r2 > 0) {
        shape.radius = std::sqrt(r2);
        return shape;
      }
      shape.kind = BoundaryShape::Kind::General;
    }
  }
  return shape;
}

double boundary_clearance(const BoundaryShape& shape, const Polynomial& s, double sign, double x, double y) {
  switch (shape.kind) {
    case BoundaryShape::Kind::Line:
      return sign * (shape.a * x + shape.b * y + shape.c) / std::hypot(shape.a, shape.b);
    case BoundaryShape::Kind::Circle:
      return sign * (shape.alpha > 0 ? 1.0 : -1.0) * (std::hypot(x - shape.cx, y - shape.cy) - shape.radius);
    case BoundaryShape::Kind::General: {
      const double pt[2] = {x, y};
      return sign * s.evaluate(std::span<const double>(pt, 2));
    }
  }
  return 0.0;
}

}  // namespace hybridnav::controller
