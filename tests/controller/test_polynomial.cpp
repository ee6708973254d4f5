#include "controller/compiled_polynomials.hpp"
#include "controller/polynomial.hpp"
#include "controller/polynomial_parser.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace hybridnav::controller;

namespace {
const VariableSet kXY = VariableSet::planar();
Polynomial P(const std::string& s, const VariableSet& v = kXY) { return parse_polynomial(s, v); }
Polynomial X() { return Polynomial::variable(0); }
Polynomial Y() { return Polynomial::variable(1); }

// Error of a parse, with its column and reason.
std::pair<std::size_t, std::string> parse_error(const std::string& s, const VariableSet& v = kXY) {
  try {
    parse_polynomial(s, v);
  } catch (const PolynomialParseError& e) {
    return {e.column(), e.reason()};
  }
  FAIL("expected a parse error for: " << s);
  return {};
}
}  // namespace

TEST_CASE("exact rational arithmetic", "[polynomial]") {
  const Polynomial third = P("1/3");
  CHECK(third * Polynomial(3) == Polynomial(1));
  CHECK(P("0.25") == P("1/4"));
  CHECK(P("1e-2") == P("1/100"));
  CHECK(P("2.5E+3") == Polynomial(2500));
  CHECK(P(".5") == P("1/2"));
  CHECK(P("0.1 + 0.2") == P("3/10"));  // exact, unlike doubles
  CHECK(to_double_nearest(Rational(1, 10)) == 0.1);
  CHECK(to_double_nearest(Rational(2, 3)) == 2.0 / 3.0);
  CHECK(to_double_nearest(Rational(-1, 3)) == -1.0 / 3.0);
}

TEST_CASE("valid parses build the expected polynomials", "[polynomial]") {
  const Polynomial x = X();
  const Polynomial y = Y();
  CHECK(P("x^4 - x^2 + y^2 - 1/100") == x.pow(4) - x.pow(2) + y.pow(2) - Polynomial(Rational(1, 100)));
  CHECK(P("1.4 - x") == Polynomial(Rational(7, 5)) - x);
  CHECK(P("-x^2") == -(x * x));  // unary minus binds looser than ^
  CHECK(P("-(x + y)") == -x - y);
  CHECK(P("2*x*y - 3") == Polynomial(2) * x * y - Polynomial(3));
  CHECK(P("(x + 1)^0") == Polynomial(1));
  CHECK(P("x / 2") == Polynomial(Rational(1, 2)) * x);
  CHECK(P("  x  +  y  ") == x + y);
  CHECK(P("x - x") == Polynomial());
  const VariableSet agents = VariableSet::agents(2);
  const Polynomial d = P("(x1 - x2)^2 + (y1 - y2)^2 - 0.25", agents);
  const Polynomial x1 = Polynomial::variable(0), y1 = Polynomial::variable(1);
  const Polynomial x2 = Polynomial::variable(2), y2 = Polynomial::variable(3);
  CHECK(d == (x1 - x2).pow(2) + (y1 - y2).pow(2) - Polynomial(Rational(1, 4)));
  CHECK(d.degree() == 2);
  CHECK(d.term_count() == 7);
}

TEST_CASE("invalid parses name the column and what was expected", "[polynomial]") {
  CHECK(parse_error("(x - 1)^2 + )") == std::make_pair<std::size_t, std::string>(13, "unexpected ')'"));
  CHECK(parse_error("x + y)") == std::make_pair<std::size_t, std::string>(6, "unexpected ')'"));
  CHECK(parse_error("x + z") == std::make_pair<std::size_t, std::string>(5, "unknown variable 'z' (known: x, y)"));
  CHECK(parse_error("x^-1") == std::make_pair<std::size_t, std::string>(3, "exponent must be a non-negative integer"));
  CHECK(parse_error("x^1.5").second == "exponent must be a non-negative integer");
  CHECK(parse_error("x^y").second == "exponent must be a non-negative integer");
  CHECK(parse_error("").second == "empty expression");
  CHECK(parse_error("x +").first == 4);
  CHECK(parse_error("(x + 1").second.find("expected ')'") == 0);
  CHECK(parse_error("2x").second == "unexpected 'x' (missing operator?)");
  CHECK(parse_error("x # y") == std::make_pair<std::size_t, std::string>(3, "unexpected character '#'"));
  CHECK(parse_error("x / y").second == "division by a non-constant polynomial");
  CHECK(parse_error("x / (1 - 1)").second == "division by zero");
  CHECK(parse_error("x^2^3").second.find("chained") != std::string::npos);
  CHECK(parse_error("x^100000").second.find("exceeds the limit") != std::string::npos);
  CHECK(parse_error("1e99999").second.find("out-of-range number") != std::string::npos);
  CHECK(parse_error(std::string(500, '(') + "x" + std::string(500, ')')).second.find("nested") != std::string::npos);
  CHECK(parse_error("(x + y + 1)^64 * (x + y + 2)^64").second.find("too large") != std::string::npos);
  // The message of what() carries the expression and a caret under the column.
  try {
    parse_polynomial("x + z", kXY);
    FAIL("no error");
  } catch (const PolynomialParseError& e) {
    CHECK(std::string(e.what()) == "unknown variable 'z' (known: x, y) at column 5\n  x + z\n      ^");
  }
}

TEST_CASE("canonical printing round-trips through the parser", "[polynomial]") {
  const VariableSet agents = VariableSet::agents(3);
  const char* samples[] = {
      "x^4 - x^2 + y^2 - 1/100", "1.4 - x", "-x", "0", "x*y - 1/3*x^2*y + 7", "(x - 1/2)^3", "-(2*x + 3*y)^2 + 0.125",
  };
  for (const char* s : samples) {
    const Polynomial p = P(s);
    const std::string printed = p.to_string(kXY);
    CAPTURE(s, printed);
    CHECK(P(printed) == p);
    CHECK(P(printed).to_string(kXY) == printed);
  }
  const Polynomial q = P("(x1 - x3)^2 + (y1 - y3)^2 - 1/4", agents);
  CHECK(P(q.to_string(agents), agents) == q);
  CHECK(P("x^4 - x^2 + y^2 - 1/100").to_string(kXY) == "x^4 - x^2 + y^2 - 1/100");
  CHECK(P("1/4 - x").to_string(kXY) == "-x + 1/4");
  // Random polynomials round-trip too.
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> coef(-20, 20), den(1, 9), ex(0, 4);
  for (int trial = 0; trial < 200; ++trial) {
    Polynomial p;
    for (int t = 0; t < 6; ++t) {
      p += Polynomial::term(Rational(coef(rng), den(rng)),
                            Monomial::variable(0, ex(rng)) * Monomial::variable(1, ex(rng)));
    }
    CHECK(P(p.to_string(kXY)) == p);
  }
}

TEST_CASE("derivative rules", "[polynomial]") {
  const Polynomial f = P("x^3*y + 2*x - y^2 + 5");
  const Polynomial g = P("x*y^2 - 1/2*x");
  CHECK(f.derivative(0) == P("3*x^2*y + 2"));
  CHECK(f.derivative(1) == P("x^3 - 2*y"));
  CHECK(Polynomial(7).derivative(0).is_zero());
  for (VarIndex v : {0u, 1u}) {
    // Linearity, product rule, power rule.
    CHECK((f + g).derivative(v) == f.derivative(v) + g.derivative(v));
    CHECK((f * g).derivative(v) == f.derivative(v) * g + f * g.derivative(v));
    CHECK(f.pow(3).derivative(v) == Polynomial(3) * f.pow(2) * f.derivative(v));
  }
  // Mixed partials commute.
  CHECK(f.derivative(0).derivative(1) == f.derivative(1).derivative(0));
  const std::vector<Polynomial> vec = {f, g};
  const PolynomialMatrix jac = jacobian(vec, 2);
  CHECK(jac.rows == 2);
  CHECK(jac.cols == 2);
  CHECK(jac(1, 0) == P("y^2 - 1/2"));
  CHECK(jac(1, 1) == P("2*x*y"));
}

TEST_CASE("substitution and renaming", "[polynomial]") {
  const Polynomial curve = P("x^4 - x^2 + y^2 - 1/100");
  const VariableSet agents = VariableSet::agents(3);
  // Agent 3's local x, y become x3, y3 (indices 4 and 5).
  const std::vector<VarIndex> to_agent3 = {4, 5};
  CHECK(curve.rename(to_agent3) == P("x3^4 - x3^2 + y3^2 - 1/100", agents));
  CHECK(curve.substitute(1, Polynomial(0)) == P("x^4 - x^2 - 1/100"));
  CHECK(P("x*y").substitute(0, P("y + 1")) == P("y^2 + y"));
  const std::vector<Polynomial> shift = {P("x - 1"), P("2*y")};
  CHECK(P("x^2 + y").substitute_all(shift) == P("x^2 - 2*x + 1 + 2*y"));
}

TEST_CASE("exact evaluation and determinant", "[polynomial]") {
  const Polynomial p = P("x^2 - 1/3*y");
  const std::vector<Rational> pt = {Rational(1, 2), Rational(3, 4)};
  CHECK(p.evaluate(std::span<const Rational>(pt)) == Rational(0));
  PolynomialMatrix m(2, 2);
  m(0, 0) = P("x");
  m(0, 1) = P("y");
  m(1, 0) = P("1");
  m(1, 1) = P("x + y");
  CHECK(determinant(m) == P("x^2 + x*y - y"));
}

TEST_CASE("compiled evaluation matches exact evaluation at random points", "[polynomial]") {
  const VariableSet agents = VariableSet::agents(3);
  const std::vector<Polynomial> polys = {
      P("x1^4 - x1^2 + y1^2 - 1/100", agents),
      P("(x1 - x2)^2 + (y1 - y2)^2 - 1/4", agents),
      P("-x3^7 + 3/2*x3^5 - y3^2*x3^3 - 49/100*x3^3 + 1/4*y3^2*x3 - 1/200*x3", agents),
      P("0", agents),
      P("7/3", agents),
      P("x1*y1*x2*y2*x3*y3 - 2*y3", agents),
  };
  const CompiledPolynomials compiled(polys, agents.size());
  REQUIRE(compiled.size() == polys.size());
  const PolynomialMatrix jac = jacobian(polys, agents.size());
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> uni(-2.0, 2.0);
  std::vector<double> x(6), values(polys.size()), dense(polys.size() * 6);
  for (int trial = 0; trial < 500; ++trial) {
    for (double& xi : x) xi = uni(rng);
    std::vector<Rational> xq;
    for (double xi : x) xq.push_back(from_double(xi));
    compiled.evaluate_dense(x, values, dense);
    for (std::size_t i = 0; i < polys.size(); ++i) {
      const double exact = to_double_nearest(polys[i].evaluate(std::span<const Rational>(xq)));
      CHECK(values[i] == Approx(exact).epsilon(1e-12).margin(1e-12));
      for (std::size_t j = 0; j < 6; ++j) {
        const double dexact = to_double_nearest(jac(i, j).evaluate(std::span<const Rational>(xq)));
        CHECK(dense[i * 6 + j] == Approx(dexact).epsilon(1e-12).margin(1e-12));
      }
    }
  }
  // The sparsity pattern lists only the structural nonzeros.
  CHECK(compiled.jacobian_nnz() == 2 + 4 + 2 + 0 + 0 + 6);
}
