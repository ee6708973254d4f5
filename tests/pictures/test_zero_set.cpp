#include "controller/polynomial.hpp"
#include "controller/polynomial_parser.hpp"
#include "pictures/zero_set.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

using namespace hybridnav::pictures;
using namespace hybridnav::controller;

namespace {
Polynomial P(const std::string& s) { return parse_polynomial(s, VariableSet::planar()); }

const PlaneBox kArena{-1.6, 1.6, -1.0, 1.0};

// Every vertex is on the zero set: |s| / |grad s| <= 1e-9 (or s is exactly 0 there).
void require_on_zero_set(const PlanarPolynomial& s, const std::vector<ZeroSetPolyline>& lines, double tol = 1e-9) {
  std::size_t count = 0;
  double worst = 0.0;
  for (const auto& line : lines) {
    for (const auto& p : line.points) {
      worst = std::max(worst, s.distance_estimate(p.x, p.y));
      ++count;
    }
  }
  INFO("vertices " << count << ", worst |s|/|grad s| " << worst);
  REQUIRE(count > 0);
  REQUIRE(worst <= tol);
}

void require_inside(const std::vector<ZeroSetPolyline>& lines, const PlaneBox& box) {
  for (const auto& line : lines) {
    for (const auto& p : line.points) {
      REQUIRE(p.x >= box.x_min - 1e-12);
      REQUIRE(p.x <= box.x_max + 1e-12);
      REQUIRE(p.y >= box.y_min - 1e-12);
      REQUIRE(p.y <= box.y_max + 1e-12);
    }
  }
}

bool on_border(PlanePoint p, const PlaneBox& b) {
  const double e = 1e-12;
  return std::abs(p.x - b.x_min) <= e || std::abs(p.x - b.x_max) <= e || std::abs(p.y - b.y_min) <= e ||
         std::abs(p.y - b.y_max) <= e;
}

double total_length(const std::vector<ZeroSetPolyline>& lines) {
  double t = 0.0;
  for (const auto& l : lines) t += polyline_length(l);
  return t;
}
}  // namespace

TEST_CASE("zero set: circles are closed, on the curve, of length 2 pi r", "[zero_set]") {
  struct Case {
    double cx, cy, r;
    double rel;  // an inscribed polygon with ~2.7 mm sides is short by about (side / r)^2 / 24
  };
  for (const Case c : {Case{0.0, 0.0, 0.35355339059327373, 1e-5}, Case{0.2, -0.1, 0.5, 1e-5},
                       Case{-1.1, 0.4, 0.05, 5e-4}, Case{0.9, 0.3, 0.01, 5e-3}}) {
    auto shifted = [](const char* var, double c0) {
      return std::string("(") + var + (c0 < 0 ? " + " : " - ") + std::to_string(std::abs(c0)) + ")^2";
    };
    const std::string text = shifted("x", c.cx) + " + " + shifted("y", c.cy) + " - " + std::to_string(c.r * c.r);
    INFO(text);
    const Polynomial s = P(text);
    const auto lines = zero_set(s, kArena);
    REQUIRE(lines.size() == 1);
    REQUIRE(lines[0].closed);
    require_on_zero_set(PlanarPolynomial(s), lines);
    // std::to_string rounds to 6 decimals: compare with the radius actually written.
    const double r_written = std::sqrt(std::stod(std::to_string(c.r * c.r)));
    CHECK(polyline_length(lines[0]) == Approx(2.0 * std::numbers::pi * r_written).epsilon(c.rel));
    // Every vertex at distance r from the centre.
    for (const auto& p : lines[0].points) CHECK(std::hypot(p.x - c.cx, p.y - c.cy) == Approx(r_written).epsilon(1e-8));
  }
}

TEST_CASE("zero set: the paper's curve x^4 - x^2 + y^2 - 1/100 is one closed curve", "[zero_set]") {
  const Polynomial s = P("x^4 - x^2 + y^2 - 1/100");
  const auto lines = zero_set(s, kArena);
  REQUIRE(lines.size() == 1);
  REQUIRE(lines[0].closed);
  require_on_zero_set(PlanarPolynomial(s), lines);
  // Extreme points: x = +-sqrt((1 + sqrt(1.04)) / 2) on y = 0, y = +-0.1 on x = 0.
  double x_max = -10.0;
  double x_min = 10.0;
  for (const auto& p : lines[0].points) {
    x_max = std::max(x_max, p.x);
    x_min = std::min(x_min, p.x);
  }
  const double x_end = std::sqrt((1.0 + std::sqrt(1.04)) / 2.0);
  CHECK(x_max == Approx(x_end).margin(1e-5));
  CHECK(x_min == Approx(-x_end).margin(1e-5));
  // The length agrees with a grid four times finer.
  ZeroSetSettings fine;
  fine.cells_along_longer_side = 4800;
  const auto reference = zero_set(s, kArena, fine);
  REQUIRE(reference.size() == 1);
  CHECK(polyline_length(lines[0]) == Approx(polyline_length(reference[0])).epsilon(2e-5));
}

TEST_CASE("zero set: a line through the box is one open polyline ending on the border", "[zero_set]") {
  const Polynomial s = P("x + 3/10*y - 1/5");
  const auto lines = zero_set(s, kArena);
  REQUIRE(lines.size() == 1);
  REQUIRE_FALSE(lines[0].closed);
  require_on_zero_set(PlanarPolynomial(s), lines);
  require_inside(lines, kArena);
  const auto& pts = lines[0].points;
  REQUIRE(on_border(pts.front(), kArena));
  REQUIRE(on_border(pts.back(), kArena));
  // From (0.2 + 0.3, -1) to (0.2 - 0.3, 1).
  CHECK(polyline_length(lines[0]) == Approx(std::hypot(0.6, 2.0)).epsilon(1e-9));

  SECTION("simplified, it keeps its two end points") {
    ZeroSetSettings o;
    o.simplify_tolerance = 1e-6;
    const auto simple = zero_set(s, kArena, o);
    REQUIRE(simple.size() == 1);
    REQUIRE(simple[0].points.size() == 2);
    CHECK(polyline_length(simple[0]) == Approx(std::hypot(0.6, 2.0)).epsilon(1e-12));
  }
  SECTION("the workspace bounds x - 1.4 and y + 0.8 cross the arena from side to side") {
    for (const char* text : {"x - 1.4", "y + 0.8", "x + 1.4", "y - 0.8"}) {
      const auto bound = zero_set(P(text), kArena);
      REQUIRE(bound.size() == 1);
      CHECK(polyline_length(bound[0]) == Approx(text[0] == 'x' ? 2.0 : 3.2).epsilon(1e-12));
    }
  }
}

TEST_CASE("zero set: empty zero sets give no polylines", "[zero_set]") {
  CHECK(zero_set(P("x^2 + y^2 + 1"), kArena).empty());
  CHECK(zero_set(P("(x - 5)^2 + y^2 - 1"), kArena).empty());  // outside the box
  CHECK(zero_set(P("3"), kArena).empty());
  CHECK(zero_set(Polynomial{}, kArena).empty());
  CHECK(zero_set(P("x^2 + y^2"), kArena).empty());  // an isolated zero: no sign change (documented)
}

TEST_CASE("zero set: several components", "[zero_set]") {
  const Polynomial s = P("(x^2 + y^2 - 1/25) * ((x - 1)^2 + y^2 - 1/25) * ((x + 1)^2 + (y - 1/2)^2 - 1/100)");
  const auto lines = zero_set(s, kArena);
  REQUIRE(lines.size() == 3);
  for (const auto& l : lines) REQUIRE(l.closed);
  require_on_zero_set(PlanarPolynomial(s), lines);
  CHECK(total_length(lines) == Approx(2.0 * std::numbers::pi * (0.2 + 0.2 + 0.1)).epsilon(1e-4));
}

TEST_CASE("zero set: curves touching the border are cut there", "[zero_set]") {
  // A circle around the box corner (1.6, 1): a quarter lies inside.
  const Polynomial s = P("(x - 1.6)^2 + (y - 1)^2 - 1/4");
  const auto lines = zero_set(s, kArena);
  REQUIRE(lines.size() == 1);
  REQUIRE_FALSE(lines[0].closed);
  require_on_zero_set(PlanarPolynomial(s), lines);
  require_inside(lines, kArena);
  REQUIRE(on_border(lines[0].points.front(), kArena));
  REQUIRE(on_border(lines[0].points.back(), kArena));
  CHECK(polyline_length(lines[0]) == Approx(std::numbers::pi * 0.5 / 2.0).epsilon(1e-4));

  // A circle crossing one side twice gives one arc; one crossing the box twice gives two arcs.
  const auto two = zero_set(P("x^2 + y^2 - 1.44"), kArena);
  REQUIRE(two.size() == 2);
  require_on_zero_set(PlanarPolynomial(P("x^2 + y^2 - 1.44")), two);
  for (const auto& l : two) {
    REQUIRE(on_border(l.points.front(), kArena));
    REQUIRE(on_border(l.points.back(), kArena));
  }

  // A zero set exactly on a row of grid nodes and on the box border.
  const PlaneBox square{-1.0, 1.0, -1.0, 1.0};
  ZeroSetSettings even;
  even.cells_along_longer_side = 100;
  const auto on_nodes = zero_set(P("y"), square, even);
  REQUIRE(on_nodes.size() == 1);
  CHECK(polyline_length(on_nodes[0]) == Approx(2.0).epsilon(1e-12));
  const auto on_edge = zero_set(P("x - 1"), square, even);
  REQUIRE(on_edge.size() == 1);
  CHECK(polyline_length(on_edge[0]) == Approx(2.0).epsilon(1e-12));
}

TEST_CASE("zero set: singular points (grad s = 0) keep every vertex on the curve", "[zero_set]") {
  SECTION("two crossing lines x^2 - y^2") {
    const PlaneBox square{-1.0, 1.0, -1.0, 1.0};
    const Polynomial s = P("x^2 - y^2");
    const auto lines = zero_set(s, square);
    REQUIRE(!lines.empty());
    require_on_zero_set(PlanarPolynomial(s), lines);
    // Near the crossing the branches are joined in some order: the length is right within a cell.
    CHECK(total_length(lines) == Approx(4.0 * std::sqrt(2.0)).margin(0.01));
  }
  SECTION("the figure eight x^4 - x^2 + y^2 through the origin") {
    const Polynomial s = P("x^4 - x^2 + y^2");
    const auto lines = zero_set(s, kArena);
    REQUIRE(!lines.empty());
    require_on_zero_set(PlanarPolynomial(s), lines);
    ZeroSetSettings fine;
    fine.cells_along_longer_side = 4000;
    CHECK(total_length(lines) == Approx(total_length(zero_set(s, kArena, fine))).margin(0.01));
  }
  SECTION("a cusp y^2 - x^3") {
    const Polynomial s = P("y^2 - x^3");
    const auto lines = zero_set(s, kArena);
    REQUIRE(!lines.empty());
    require_on_zero_set(PlanarPolynomial(s), lines);
  }
}

TEST_CASE("zero set: slices of multi-agent polynomials", "[zero_set]") {
  // (x1 - x2)^2 + (y1 - y2)^2 - 1/4 with robot 2 fixed at (0.3, 0.1): a circle of radius 0.5 in (x1, y1).
  const Polynomial s = parse_polynomial("(x1 - x2)^2 + (y1 - y2)^2 - 1/4", VariableSet::agents(2));
  const std::vector<double> state{0.0, 0.0, 0.3, 0.1};
  const PlanarPolynomial slice(s, 0, 1, state);
  const auto lines = zero_set(slice, kArena);
  REQUIRE(lines.size() == 1);
  REQUIRE(lines[0].closed);
  require_on_zero_set(slice, lines);
  for (const auto& p : lines[0].points) CHECK(std::hypot(p.x - 0.3, p.y - 0.1) == Approx(0.5).epsilon(1e-9));
  // Robot 2's variables as x, y with robot 1 fixed.
  const PlanarPolynomial other(s, 2, 3, std::vector<double>{-0.5, 0.2});
  const auto lines2 = zero_set(other, kArena);
  REQUIRE(lines2.size() == 1);
  for (const auto& p : lines2[0].points) CHECK(std::hypot(p.x + 0.5, p.y - 0.2) == Approx(0.5).epsilon(1e-9));
  // A variable that is neither x nor y and has no value.
  CHECK_THROWS_AS(PlanarPolynomial(s, 0, 1, std::vector<double>{0.0, 0.0}), std::invalid_argument);
  // Gradient against finite differences.
  double gx = 0.0;
  double gy = 0.0;
  slice.value_gradient(0.7, -0.2, gx, gy);
  CHECK(gx == Approx(2.0 * (0.7 - 0.3)));
  CHECK(gy == Approx(2.0 * (-0.2 - 0.1)));
}

TEST_CASE("zero set: common zeros of several polynomials", "[zero_set]") {
  SECTION("a goal point {x + 1, y + 0.5}") {
    const std::vector<Polynomial> goal{P("x + 1"), P("y + 0.5")};
    const CommonZeroSet z = common_zero_set(goal, kArena);
    CHECK(z.curves.empty());
    REQUIRE(z.points.size() == 1);
    CHECK(z.points[0].x == Approx(-1.0).margin(1e-14));
    CHECK(z.points[0].y == Approx(-0.5).margin(1e-14));
  }
  SECTION("a circle and a line meet twice") {
    const std::vector<Polynomial> two{P("x^2 + y^2 - 1"), P("y - x")};
    const CommonZeroSet z = common_zero_set(two, kArena);
    CHECK(z.curves.empty());
    REQUIRE(z.points.size() == 2);
    for (const auto& p : z.points) {
      CHECK(std::abs(p.x) == Approx(std::sqrt(0.5)).epsilon(1e-12));
      CHECK(p.x == Approx(p.y).margin(1e-12));
    }
  }
  SECTION("three polynomials with one common zero") {
    const std::vector<Polynomial> three{P("x - 1"), P("y - 0.5"), P("x + y - 1.5")};
    const CommonZeroSet z = common_zero_set(three, kArena);
    REQUIRE(z.points.size() == 1);
    CHECK(z.points[0].x == Approx(1.0));
    CHECK(z.points[0].y == Approx(0.5));
  }
  SECTION("no common zero, or one outside the box") {
    CHECK(common_zero_set(std::vector<Polynomial>{P("x - 1"), P("x + 1")}, kArena).points.empty());
    CHECK(common_zero_set(std::vector<Polynomial>{P("x - 1"), P("y - 5")}, kArena).points.empty());
    CHECK(common_zero_set(std::vector<Polynomial>{P("x - 1"), P("y"), P("x + y")}, kArena).points.empty());
  }
  SECTION("a common curve") {
    const std::vector<Polynomial> same{P("x^2 + y^2 - 1/4"), P("2*x^2 + 2*y^2 - 1/2")};
    const CommonZeroSet z = common_zero_set(same, kArena);
    CHECK(z.points.empty());
    REQUIRE(z.curves.size() == 1);
    CHECK(polyline_length(z.curves[0]) == Approx(std::numbers::pi).epsilon(1e-4));
  }
  SECTION("one polynomial: its zero set") {
    const std::vector<Polynomial> one{P("x^2 + y^2 - 1/4")};
    const CommonZeroSet z = common_zero_set(one, kArena);
    CHECK(z.points.empty());
    REQUIRE(z.curves.size() == 1);
  }
}

TEST_CASE("zero set: bad rectangles and cell sizes are refused", "[zero_set]") {
  const Polynomial s = P("x - y");
  CHECK_THROWS_AS(zero_set(s, PlaneBox{1.0, 1.0, 0.0, 1.0}), std::invalid_argument);
  CHECK_THROWS_AS(zero_set(s, PlaneBox{0.0, 1.0, 0.0, std::nan("")}), std::invalid_argument);
  ZeroSetSettings o;
  o.cell_size = -1.0;
  CHECK_THROWS_AS(zero_set(s, kArena, o), std::invalid_argument);
  o.cell_size = 1e-7;
  CHECK_THROWS_AS(zero_set(s, kArena, o), std::invalid_argument);  // too many cells
  o.cell_size = 0.5;                                               // a coarse grid still works
  const auto coarse = zero_set(s, kArena, o);
  REQUIRE(coarse.size() == 1);
  require_on_zero_set(PlanarPolynomial(s), coarse);
}
