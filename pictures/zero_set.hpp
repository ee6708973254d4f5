#pragma once
// Zero sets of planar polynomials as polylines, for pictures: marching squares on a fine grid over a
// rectangle, every vertex refined onto the zero set (Newton steps along the gradient, or a root on
// its grid edge), segments joined into open and closed polylines. Also the common zeros of several
// polynomials (goal points such as {x + 1 = 0, y + 0.5 = 0}). Pure math: no files, no drawing.
//
// Limits: a zero set along which s does not change sign (an even-multiplicity factor such as
// (x^2 + y^2 - 1)^2, or an isolated zero such as x^2 + y^2) has no sign change on the grid and is
// not found; near a singular point (grad s = 0, e.g. the crossing of x^2 - y^2) the branches are
// joined in some order, but every vertex is still on the zero set.

#include "controller/polynomial.hpp"

#include <cstddef>
#include <span>
#include <vector>

namespace hybridnav::pictures {

/// A point of the plane (the units of the polynomial's variables, m for scenarios).
struct PlanePoint {
  double x{0.0};
  double y{0.0};
  friend bool operator==(const PlanePoint&, const PlanePoint&) = default;
};

/// An axis-aligned rectangle [x_min, x_max] x [y_min, y_max].
struct PlaneBox {
  double x_min{-1.6};
  double x_max{1.6};
  double y_min{-1.0};
  double y_max{1.0};
};

/// A piece of a zero set: vertices in order; closed means the last vertex joins the first (the
/// first vertex is not repeated). Open polylines end on the rectangle's border or, rarely, where
/// the grid loses the curve (at a singular point).
struct ZeroSetPolyline {
  std::vector<PlanePoint> points;
  bool closed{false};
};

/// How finely the zero set is sampled and refined.
struct ZeroSetSettings {
  /// Grid cell side; 0 chooses it from the rectangle: its longer side / cells_along_longer_side.
  double cell_size{0.0};
  /// Used when cell_size is 0: about 2.7 mm cells for a 3.2 m x 2 m arena.
  int cells_along_longer_side{1200};
  /// Newton iterations per vertex at most (each vertex also stays within one cell of its edge).
  int newton_iterations{12};
  /// Drop vertices while the polyline stays within this distance of the dropped ones
  /// (Douglas-Peucker); 0 keeps every vertex. Kept vertices are still on the zero set.
  double simplify_tolerance{0.0};
};

/// A polynomial in two variables, in double precision, evaluated with its gradient.
class PlanarPolynomial {
 public:
  PlanarPolynomial() = default;
  /// s with variable x_var as x and y_var as y; every other variable i is fixed at fixed[i]
  /// (fixed may be shorter than the variables that occur only when they are x_var or y_var;
  /// throws std::invalid_argument otherwise). Coefficients are rounded to the nearest double.
  PlanarPolynomial(const controller::Polynomial& s, controller::VarIndex x_var = 0, controller::VarIndex y_var = 1,
                   std::span<const double> fixed = {});

  /// s(x, y).
  double value(double x, double y) const;
  /// s(x, y) and its gradient (ds/dx, ds/dy).
  double value_gradient(double x, double y, double& dsdx, double& dsdy) const;
  /// |s| / |grad s| at (x, y): the first-order distance to the zero set (0 where s = 0;
  /// +infinity where grad s = 0 and s != 0).
  double distance_estimate(double x, double y) const;
  /// Highest power of x and of y.
  unsigned degree_x() const { return degree_x_; }
  unsigned degree_y() const { return degree_y_; }
  /// Whether the polynomial is a constant (its zero set is empty or everything).
  bool is_constant() const { return degree_x_ == 0 && degree_y_ == 0; }

 private:
  // coeff_[ey * (degree_x_ + 1) + ex] multiplies x^ex y^ey.
  std::vector<double> coeff_;
  unsigned degree_x_{0};
  unsigned degree_y_{0};
};

/// The zero set of s inside box as polylines (s in variables x = 0, y = 1). Several components
/// give several polylines; an empty zero set gives none; a constant s gives none. Every vertex v
/// satisfies |s(v)| <= ~1e-12 |grad s(v)| (checked by the tests at 1e-9) unless grad s(v) is 0.
/// Throws std::invalid_argument for an empty or non-finite box or a bad cell size.
std::vector<ZeroSetPolyline> zero_set(const controller::Polynomial& s, const PlaneBox& box,
                                      const ZeroSetSettings& options = {});

/// The same for an already converted polynomial (e.g. one variable pair of a multi-agent
/// polynomial with the others fixed).
std::vector<ZeroSetPolyline> zero_set(const PlanarPolynomial& s, const PlaneBox& box,
                                      const ZeroSetSettings& options = {});

/// The common zero set of several polynomials in x, y inside box: the pieces of the first one's
/// zero set on which all others vanish too (curves), and the isolated common zeros (points), each
/// refined by Newton's method on pairs of the polynomials and kept when every polynomial vanishes
/// there (|s_k| <= point_tolerance |grad s_k|). With one polynomial, curves is its zero set.
struct CommonZeroSet {
  std::vector<ZeroSetPolyline> curves;
  std::vector<PlanePoint> points;
};
CommonZeroSet common_zero_set(std::span<const controller::Polynomial> polys, const PlaneBox& box,
                              const ZeroSetSettings& options = {}, double point_tolerance = 1e-9);

/// Total length of a polyline (closing segment included when closed).
double polyline_length(const ZeroSetPolyline& line);

}  // namespace hybridnav::pictures
