#pragma once
// Recognises lines and circles among obstacle boundary polynomials, so that clearances can be
// reported as distances (m) for them, and as the polynomial's value otherwise.

#include "controller/polynomial.hpp"

namespace hybridnav::controller {

/// The shape of a boundary s(x, y) = 0.
struct BoundaryShape {
  enum class Kind { Line, Circle, General };
  Kind kind{Kind::General};
  // Line: s = a x + b y + c. Circle: s = alpha ((x - cx)^2 + (y - cy)^2 - radius^2).
  double a{0.0}, b{0.0}, c{0.0};
  double alpha{0.0}, cx{0.0}, cy{0.0}, radius{0.0};
};

/// Classifies s (a polynomial in x = variable 0, y = variable 1).
BoundaryShape classify_boundary(const Polynomial& s);

/// Clearance of the point (x, y) from the boundary, positive on the free side: a signed distance
/// (m) for lines and circles, sign * s(x, y) otherwise. sign = +1 when s > 0 is free.
double boundary_clearance(const BoundaryShape& shape, const Polynomial& s, double sign, double x, double y);

}  // namespace hybridnav::controller
