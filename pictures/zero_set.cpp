#include "pictures/zero_set.hpp"

#include "controller/rational.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace hybridnav::pictures {

// ---------------------------------------------------------------------------------------------
// PlanarPolynomial

PlanarPolynomial::PlanarPolynomial(const controller::Polynomial& s, controller::VarIndex x_var,
                                   controller::VarIndex y_var, std::span<const double> fixed) {
  if (x_var == y_var) throw std::invalid_argument("zero set: the x and y variables must differ");
  // First pass: degrees in x and y.
  for (const auto& [mono, coeff] : s.terms()) {
    degree_x_ = std::max(degree_x_, mono.exponent_of(x_var));
    degree_y_ = std::max(degree_y_, mono.exponent_of(y_var));
  }
  coeff_.assign(static_cast<std::size_t>(degree_x_ + 1) * (degree_y_ + 1), 0.0);
  for (const auto& [mono, coeff] : s.terms()) {
    double c = controller::to_double_nearest(coeff);
    unsigned ex = 0;
    unsigned ey = 0;
    for (const auto& [var, exponent] : mono.factors()) {
      if (var == x_var) {
        ex = exponent;
      } else if (var == y_var) {
        ey = exponent;
      } else {
        if (var >= fixed.size()) {
          throw std::invalid_argument("zero set: variable " + std::to_string(var) +
                                      " is neither x nor y and has no fixed value");
        }
        c *= std::pow(fixed[var], static_cast<double>(exponent));
      }
    }
    coeff_[static_cast<std::size_t>(ey) * (degree_x_ + 1) + ex] += c;
  }
  // Trim degrees whose coefficients all vanished after fixing the other variables.
  auto column_zero = [&](unsigned ex) {
    for (unsigned ey = 0; ey <= degree_y_; ++ey) {
      if (coeff_[static_cast<std::size_t>(ey) * (degree_x_ + 1) + ex] != 0.0) return false;
    }
    return true;
  };
  auto row_zero = [&](unsigned ey) {
    for (unsigned ex = 0; ex <= degree_x_; ++ex) {
      if (coeff_[static_cast<std::size_t>(ey) * (degree_x_ + 1) + ex] != 0.0) return false;
    }
    return true;
  };
  unsigned dx = degree_x_;
  while (dx > 0 && column_zero(dx)) --dx;
  unsigned dy = degree_y_;
  while (dy > 0 && row_zero(dy)) --dy;
  if (dx != degree_x_ || dy != degree_y_) {
    std::vector<double> trimmed(static_cast<std::size_t>(dx + 1) * (dy + 1));
    for (unsigned ey = 0; ey <= dy; ++ey) {
      for (unsigned ex = 0; ex <= dx; ++ex) {
        trimmed[static_cast<std::size_t>(ey) * (dx + 1) + ex] =
            coeff_[static_cast<std::size_t>(ey) * (degree_x_ + 1) + ex];
      }
    }
    coeff_ = std::move(trimmed);
    degree_x_ = dx;
    degree_y_ = dy;
  }
}

double PlanarPolynomial::value(double x, double y) const {
  if (coeff_.empty()) return 0.0;
  const std::size_t stride = degree_x_ + 1;
  double result = 0.0;
  for (unsigned ey = degree_y_ + 1; ey-- > 0;) {
    const double* row = coeff_.data() + ey * stride;
    double r = 0.0;
    for (unsigned ex = degree_x_ + 1; ex-- > 0;) r = r * x + row[ex];
    result = result * y + r;
  }
  return result;
}

double PlanarPolynomial::value_gradient(double x, double y, double& dsdx, double& dsdy) const {
  dsdx = 0.0;
  dsdy = 0.0;
  if (coeff_.empty()) return 0.0;
  const std::size_t stride = degree_x_ + 1;
  double v = 0.0;   // s
  double vx = 0.0;  // ds/dx
  double vy = 0.0;  // ds/dy
  for (unsigned ey = degree_y_ + 1; ey-- > 0;) {
    const double* row = coeff_.data() + ey * stride;
    double r = 0.0;
    double rx = 0.0;
    for (unsigned ex = degree_x_ + 1; ex-- > 0;) {
      rx = rx * x + r;
      r = r * x + row[ex];
    }
    vy = vy * y + v;
    v = v * y + r;
    vx = vx * y + rx;
  }
  dsdx = vx;
  dsdy = vy;
  return v;
}

double PlanarPolynomial::distance_estimate(double x, double y) const {
  double gx = 0.0;
  double gy = 0.0;
  const double v = value_gradient(x, y, gx, gy);
  if (v == 0.0) return 0.0;
  const double g = std::hypot(gx, gy);
  if (g == 0.0) return std::numeric_limits<double>::infinity();
  return std::abs(v) / g;
}

// ---------------------------------------------------------------------------------------------
// Marching squares

namespace {

bool positive(double v) { return v >= 0.0; }

struct Grid {
  PlaneBox box;
  std::size_t nx{0};  // cells along x
  std::size_t ny{0};  // cells along y
  double hx{0.0};
  double hy{0.0};
  double x(std::size_t i) const { return i == nx ? box.x_max : box.x_min + static_cast<double>(i) * hx; }
  double y(std::size_t j) const { return j == ny ? box.y_max : box.y_min + static_cast<double>(j) * hy; }
};

Grid make_grid(const PlaneBox& box, const ZeroSetSettings& options) {
  const double w = box.x_max - box.x_min;
  const double h = box.y_max - box.y_min;
  if (!std::isfinite(box.x_min) || !std::isfinite(box.x_max) || !std::isfinite(box.y_min) ||
      !std::isfinite(box.y_max) || !(w > 0.0) || !(h > 0.0)) {
    throw std::invalid_argument("zero set: the rectangle must be finite and have positive width and height");
  }
  double cell = options.cell_size;
  if (cell == 0.0) {
    if (options.cells_along_longer_side < 1) {
      throw std::invalid_argument("zero set: cells_along_longer_side must be at least 1");
    }
    cell = std::max(w, h) / options.cells_along_longer_side;
  }
  if (!std::isfinite(cell) || !(cell > 0.0)) throw std::invalid_argument("zero set: the cell size must be positive");
  Grid g;
  g.box = box;
  g.nx = static_cast<std::size_t>(std::max(1.0, std::ceil(w / cell - 1e-9)));
  g.ny = static_cast<std::size_t>(std::max(1.0, std::ceil(h / cell - 1e-9)));
  if (static_cast<double>(g.nx) * static_cast<double>(g.ny) > 1e8) {
    throw std::invalid_argument("zero set: the grid would have more than 1e8 cells; choose a larger cell size");
  }
  g.hx = w / static_cast<double>(g.nx);
  g.hy = h / static_cast<double>(g.ny);
  return g;
}

// A root of s on the segment a-b, where s(a) and s(b) have different signs (Illinois method).
PlanePoint edge_root(const PlanarPolynomial& s, PlanePoint a, PlanePoint b, double sa, double sb) {
  if (sa == 0.0) return a;
  if (sb == 0.0) return b;
  double t0 = 0.0;
  double t1 = 1.0;
  double f0 = sa;
  double f1 = sb;
  int side = 0;
  double best_t = std::abs(f0) < std::abs(f1) ? t0 : t1;
  double best_f = std::min(std::abs(f0), std::abs(f1));
  for (int it = 0; it < 200 && t1 - t0 > 1e-17; ++it) {
    double t = (t0 * f1 - t1 * f0) / (f1 - f0);
    if (!(t > t0 && t < t1)) t = 0.5 * (t0 + t1);
    const double f = s.value(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
    if (std::abs(f) < best_f) {
      best_f = std::abs(f);
      best_t = t;
    }
    if (f == 0.0) break;
    if (positive(f) == positive(f0)) {
      t0 = t;
      f0 = f;
      if (side == -1) f1 *= 0.5;
      side = -1;
    } else {
      t1 = t;
      f1 = f;
      if (side == 1) f0 *= 0.5;
      side = 1;
    }
  }
  return {a.x + best_t * (b.x - a.x), a.y + best_t * (b.y - a.y)};
}

// Newton steps along the gradient from p; returns false when they do not settle within max_move.
bool newton_project(const PlanarPolynomial& s, PlanePoint& p, double max_move, int iterations) {
  const PlanePoint start = p;
  PlanePoint q = p;
  for (int it = 0; it < iterations; ++it) {
    double gx = 0.0;
    double gy = 0.0;
    const double v = s.value_gradient(q.x, q.y, gx, gy);
    if (v == 0.0) break;
    const double g2 = gx * gx + gy * gy;
    if (!(g2 > 0.0) || !std::isfinite(g2)) return false;
    const double k = v / g2;
    const double step = std::abs(k) * std::sqrt(g2);
    q.x -= k * gx;
    q.y -= k * gy;
    if (std::hypot(q.x - start.x, q.y - start.y) > max_move) return false;
    if (step <= 1e-16 * (1.0 + std::abs(q.x) + std::abs(q.y))) break;
  }
  if (!(s.distance_estimate(q.x, q.y) <= 1e-12 * (1.0 + std::abs(q.x) + std::abs(q.y)))) return false;
  p = q;
  return true;
}

double point_distance(PlanePoint a, PlanePoint b) { return std::hypot(a.x - b.x, a.y - b.y); }

// Distance of p from the segment a-b.
double segment_distance(PlanePoint p, PlanePoint a, PlanePoint b) {
  const double dx = b.x - a.x;
  const double dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  if (len2 == 0.0) return point_distance(p, a);
  const double t = std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / len2, 0.0, 1.0);
  return point_distance(p, {a.x + t * dx, a.y + t * dy});
}

// Douglas-Peucker on points[first..last] (both kept), marking kept vertices.
void simplify_range(const std::vector<PlanePoint>& points, std::size_t first, std::size_t last, double tol,
                    std::vector<char>& keep) {
  std::vector<std::pair<std::size_t, std::size_t>> stack{{first, last}};
  keep[first] = 1;
  keep[last] = 1;
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    if (b <= a + 1) continue;
    double worst = -1.0;
    std::size_t worst_i = a;
    for (std::size_t i = a + 1; i < b; ++i) {
      const double d = segment_distance(points[i], points[a], points[b]);
      if (d > worst) {
        worst = d;
        worst_i = i;
      }
    }
    if (worst > tol) {
      keep[worst_i] = 1;
      stack.push_back({a, worst_i});
      stack.push_back({worst_i, b});
    }
  }
}

void simplify(ZeroSetPolyline& line, double tol) {
  auto& pts = line.points;
  if (tol <= 0.0 || pts.size() < 3) return;
  std::vector<char> keep(pts.size(), 0);
  if (line.closed) {
    // Split the loop at vertex 0 and the vertex farthest from it.
    std::size_t far = 0;
    double far_d = -1.0;
    for (std::size_t i = 1; i < pts.size(); ++i) {
      const double d = point_distance(pts[i], pts[0]);
      if (d > far_d) {
        far_d = d;
        far = i;
      }
    }
    std::vector<PlanePoint> loop = pts;
    loop.push_back(pts[0]);
    std::vector<char> keep_loop(loop.size(), 0);
    simplify_range(loop, 0, far, tol, keep_loop);
    simplify_range(loop, far, loop.size() - 1, tol, keep_loop);
    for (std::size_t i = 0; i < pts.size(); ++i) keep[i] = keep_loop[i];
  } else {
    simplify_range(pts, 0, pts.size() - 1, tol, keep);
  }
  std::vector<PlanePoint> out;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (keep[i]) out.push_back(pts[i]);
  }
  pts = std::move(out);
  if (line.closed && pts.size() < 3) line.closed = false;
}

}  // namespace

std::vector<ZeroSetPolyline> zero_set(const controller::Polynomial& s, const PlaneBox& box,
                                      const ZeroSetSettings& options) {
  return zero_set(PlanarPolynomial(s), box, options);
}

std::vector<ZeroSetPolyline> zero_set(const PlanarPolynomial& s, const PlaneBox& box, const ZeroSetSettings& options) {
  const Grid g = make_grid(box, options);
  if (s.is_constant()) return {};
  const std::size_t nx = g.nx;
  const std::size_t ny = g.ny;

  // One row of cells at a time, so memory stays O(nx): node values of the rows below and above,
  // the vertex (or -1) on each horizontal edge of both rows and on each vertical edge between them.
  std::vector<PlanePoint> vertices;
  std::vector<std::array<std::int32_t, 2>> neighbours;
  const double max_move = std::max(g.hx, g.hy);
  auto add_vertex = [&](PlanePoint a, PlanePoint b, double va, double vb, bool on_border) {
    const double t = va / (va - vb);
    PlanePoint p{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
    // Border vertices stay on the border: they are refined along their edge only.
    if (on_border || !newton_project(s, p, max_move, options.newton_iterations)) p = edge_root(s, a, b, va, vb);
    vertices.push_back(p);
    neighbours.push_back({-1, -1});
    return static_cast<std::int32_t>(vertices.size() - 1);
  };
  auto link = [&](std::int32_t a, std::int32_t b) {
    if (a < 0 || b < 0 || a == b) return;
    auto attach = [&](std::int32_t from, std::int32_t to) {
      auto& n = neighbours[static_cast<std::size_t>(from)];
      if (n[0] < 0) {
        n[0] = to;
      } else if (n[1] < 0) {
        n[1] = to;
      }
    };
    attach(a, b);
    attach(b, a);
  };
  std::vector<double> xs(nx + 1);
  for (std::size_t i = 0; i <= nx; ++i) xs[i] = g.x(i);
  std::vector<double> low(nx + 1);
  std::vector<double> high(nx + 1);
  std::vector<std::int32_t> low_h(nx, -1);
  std::vector<std::int32_t> high_h(nx, -1);
  std::vector<std::int32_t> vert(nx + 1, -1);
  auto fill_row = [&](std::size_t j, std::vector<double>& values, std::vector<std::int32_t>& h_edges) {
    const double y = g.y(j);
    for (std::size_t i = 0; i <= nx; ++i) values[i] = s.value(xs[i], y);
    const bool border = j == 0 || j == ny;
    for (std::size_t i = 0; i < nx; ++i) {
      h_edges[i] = positive(values[i]) != positive(values[i + 1])
                       ? add_vertex({xs[i], y}, {xs[i + 1], y}, values[i], values[i + 1], border)
                       : -1;
    }
  };

  // Segments per cell; corners 0 BL, 1 BR, 2 TR, 3 TL; edges 0 bottom, 1 right, 2 top, 3 left.
  static constexpr std::array<std::array<int, 2>, 16> kSegments{{
      {-1, -1},
      {3, 0},
      {0, 1},
      {3, 1},
      {1, 2},
      {-2, -1},
      {0, 2},
      {3, 2},
      {2, 3},
      {0, 2},
      {-2, -1},
      {1, 2},
      {3, 1},
      {0, 1},
      {3, 0},
      {-1, -1},
  }};
  fill_row(0, low, low_h);
  for (std::size_t j = 0; j < ny; ++j) {
    fill_row(j + 1, high, high_h);
    const double y0 = g.y(j);
    const double y1 = g.y(j + 1);
    for (std::size_t i = 0; i <= nx; ++i) {
      vert[i] = positive(low[i]) != positive(high[i])
                    ? add_vertex({xs[i], y0}, {xs[i], y1}, low[i], high[i], i == 0 || i == nx)
                    : -1;
    }
    for (std::size_t i = 0; i < nx; ++i) {
      const int index = (positive(low[i]) ? 1 : 0) | (positive(low[i + 1]) ? 2 : 0) | (positive(high[i + 1]) ? 4 : 0) |
                        (positive(high[i]) ? 8 : 0);
      if (index == 0 || index == 15) continue;
      const std::array<std::int32_t, 4> e{low_h[i], vert[i + 1], high_h[i], vert[i]};
      const auto& seg = kSegments[static_cast<std::size_t>(index)];
      if (seg[0] == -2) {
        // Saddle: decide by the value at the cell centre.
        const bool centre = positive(s.value(0.5 * (xs[i] + xs[i + 1]), 0.5 * (y0 + y1)));
        const bool diagonal_02 = index == 5;  // corners 0 and 2 positive
        if (centre == diagonal_02) {
          // The positive corners are connected: cut off corners 1 and 3.
          link(e[0], e[1]);
          link(e[2], e[3]);
        } else {
          // Cut off corners 0 and 2.
          link(e[3], e[0]);
          link(e[1], e[2]);
        }
        continue;
      }
      link(e[static_cast<std::size_t>(seg[0])], e[static_cast<std::size_t>(seg[1])]);
    }
    std::swap(low, high);
    std::swap(low_h, high_h);
  }
  if (vertices.empty()) return {};

  // Walk the chains: open ones from their ends first, then the loops.
  std::vector<char> visited(vertices.size(), 0);
  std::vector<ZeroSetPolyline> lines;
  auto walk = [&](std::int32_t start, bool closed) {
    ZeroSetPolyline line;
    line.closed = closed;
    std::int32_t prev = -1;
    std::int32_t cur = start;
    while (cur >= 0 && !visited[static_cast<std::size_t>(cur)]) {
      visited[static_cast<std::size_t>(cur)] = 1;
      line.points.push_back(vertices[static_cast<std::size_t>(cur)]);
      const auto& n = neighbours[static_cast<std::size_t>(cur)];
      const std::int32_t next = n[0] != prev && n[0] >= 0 ? n[0] : (n[1] != prev ? n[1] : -1);
      prev = cur;
      cur = next;
    }
    // Merge vertices that refinement put on the same spot (a node where s is exactly 0).
    const double eps =
        1e-12 * (1.0 + std::abs(g.box.x_max) + std::abs(g.box.x_min) + std::abs(g.box.y_max) + std::abs(g.box.y_min));
    std::vector<PlanePoint> pts;
    for (const auto& p : line.points) {
      if (pts.empty() || point_distance(pts.back(), p) > eps) pts.push_back(p);
    }
    if (closed && pts.size() > 1 && point_distance(pts.front(), pts.back()) <= eps) pts.pop_back();
    line.points = std::move(pts);
    if (line.closed && line.points.size() < 3) line.closed = false;
    if (line.points.size() >= 2) {
      simplify(line, options.simplify_tolerance);
      lines.push_back(std::move(line));
    }
  };
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    const auto& n = neighbours[v];
    if (!visited[v] && (n[0] < 0 || n[1] < 0)) walk(static_cast<std::int32_t>(v), false);
  }
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    if (!visited[v]) walk(static_cast<std::int32_t>(v), true);
  }
  return lines;
}

// ---------------------------------------------------------------------------------------------
// Common zeros

namespace {

// Newton's method on the square system (p, q) = 0 from start; false when it does not converge.
bool newton_pair(const PlanarPolynomial& p, const PlanarPolynomial& q, PlanePoint& point) {
  PlanePoint z = point;
  for (int it = 0; it < 60; ++it) {
    double px = 0.0;
    double py = 0.0;
    double qx = 0.0;
    double qy = 0.0;
    const double pv = p.value_gradient(z.x, z.y, px, py);
    const double qv = q.value_gradient(z.x, z.y, qx, qy);
    if (pv == 0.0 && qv == 0.0) break;
    const double det = px * qy - py * qx;
    if (!std::isfinite(det) || det == 0.0) return false;
    const double dx = (qy * pv - py * qv) / det;
    const double dy = (px * qv - qx * pv) / det;
    z.x -= dx;
    z.y -= dy;
    if (!std::isfinite(z.x) || !std::isfinite(z.y)) return false;
    if (std::hypot(dx, dy) <= 1e-16 * (1.0 + std::abs(z.x) + std::abs(z.y))) break;
  }
  point = z;
  return true;
}

}  // namespace

CommonZeroSet common_zero_set(std::span<const controller::Polynomial> polys, const PlaneBox& box,
                              const ZeroSetSettings& options, double point_tolerance) {
  CommonZeroSet out;
  if (polys.empty()) return out;
  std::vector<PlanarPolynomial> planar;
  planar.reserve(polys.size());
  for (const auto& p : polys) planar.emplace_back(p);
  if (planar.size() == 1) {
    out.curves = zero_set(planar[0], box, options);
    return out;
  }
  ZeroSetSettings fine = options;
  fine.simplify_tolerance = 0.0;
  const double slack = 1e-9 * (1.0 + std::abs(box.x_max - box.x_min) + std::abs(box.y_max - box.y_min));
  const double curve_tolerance = 1e-7;
  auto on_all = [&](PlanePoint v, double tol) {
    for (const auto& q : planar) {
      if (!(q.distance_estimate(v.x, v.y) <= tol)) return false;
    }
    return true;
  };

  for (std::size_t base = 0; base < planar.size(); ++base) {
    const std::vector<ZeroSetPolyline> lines = zero_set(planar[base], box, fine);
    if (base == 0) {
      // Curves: the runs of the first zero set on which every polynomial vanishes.
      for (const auto& line : lines) {
        const std::size_t n = line.points.size();
        std::vector<char> on(n);
        bool all = true;
        for (std::size_t i = 0; i < n; ++i) {
          on[i] = on_all(line.points[i], curve_tolerance) ? 1 : 0;
          all = all && on[i];
        }
        if (all) {
          ZeroSetPolyline piece = line;
          simplify(piece, options.simplify_tolerance);
          out.curves.push_back(std::move(piece));
          continue;
        }
        for (std::size_t i = 0; i < n;) {
          if (!on[i]) {
            ++i;
            continue;
          }
          std::size_t k = i;
          while (k < n && on[k]) ++k;
          if (k - i >= 2) {
            ZeroSetPolyline piece;
            piece.points.assign(line.points.begin() + static_cast<std::ptrdiff_t>(i),
                                line.points.begin() + static_cast<std::ptrdiff_t>(k));
            simplify(piece, options.simplify_tolerance);
            out.curves.push_back(std::move(piece));
          }
          i = k;
        }
      }
    }
    // Points: where another polynomial changes sign along this zero set.
    for (std::size_t other = 0; other < planar.size(); ++other) {
      if (other == base) continue;
      const PlanarPolynomial& q = planar[other];
      for (const auto& line : lines) {
        const std::size_t n = line.points.size();
        const std::size_t segments = line.closed ? n : n - 1;
        for (std::size_t i = 0; i < segments; ++i) {
          const PlanePoint a = line.points[i];
          const PlanePoint b = line.points[(i + 1) % n];
          const double qa = q.value(a.x, a.y);
          const double qb = q.value(b.x, b.y);
          if (positive(qa) == positive(qb) && qa != 0.0) continue;
          const double t = qa == qb ? 0.0 : qa / (qa - qb);
          PlanePoint z{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
          if (!newton_pair(planar[base], q, z)) continue;
          if (z.x < box.x_min - slack || z.x > box.x_max + slack || z.y < box.y_min - slack ||
              z.y > box.y_max + slack) {
            continue;
          }
          if (!on_all(z, point_tolerance)) continue;
          // Not a point of a common curve, not found before.
          bool known = false;
          for (const auto& p : out.points) known = known || point_distance(p, z) <= 1e-7;
          for (const auto& c : out.curves) {
            for (std::size_t k = 0; k + 1 < c.points.size() && !known; ++k) {
              known = segment_distance(z, c.points[k], c.points[k + 1]) <= 1e-6;
            }
          }
          if (!known) out.points.push_back(z);
        }
      }
    }
  }
  return out;
}

double polyline_length(const ZeroSetPolyline& line) {
  double total = 0.0;
  const std::size_t n = line.points.size();
  for (std::size_t i = 0; i + 1 < n; ++i) total += point_distance(line.points[i], line.points[i + 1]);
  if (line.closed && n > 2) total += point_distance(line.points[n - 1], line.points[0]);
  return total;
}

}  // namespace hybridnav::pictures
