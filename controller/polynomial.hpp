#pragma once
// Sparse multivariate polynomials with exact rational coefficients over indexed variables.
// Variable names live in a VariableSet, used to parse and print; a Polynomial stores indices.

#include "controller/rational.hpp"

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hybridnav::controller {

using VarIndex = std::uint32_t;

/// Names of the variables a polynomial is written in; index i is the i-th name.
class VariableSet {
 public:
  VariableSet() = default;
  explicit VariableSet(std::vector<std::string> names);

  /// The planar variables of one agent: {"x", "y"}.
  static VariableSet planar();
  /// The state variables of N agents: {"x1", "y1", ..., "xN", "yN"} (x_i has index 2(i-1)).
  static VariableSet agents(std::size_t n_agents);

  std::size_t size() const { return names_.size(); }
  const std::string& name(VarIndex i) const { return names_.at(i); }
  const std::vector<std::string>& names() const { return names_; }
  /// Index of a name, or -1 when it is not in the set.
  long find(std::string_view name) const;
  /// "x, y": the names joined for messages.
  std::string joined() const;

 private:
  std::vector<std::string> names_;
};

/// A monomial: (variable, exponent) pairs sorted by variable, exponents positive.
class Monomial {
 public:
  Monomial() = default;
  /// The monomial var^exponent (the constant 1 when exponent is 0).
  static Monomial variable(VarIndex var, std::uint32_t exponent = 1);

  const std::vector<std::pair<VarIndex, std::uint32_t>>& factors() const { return factors_; }
  std::uint32_t degree() const;
  std::uint32_t exponent_of(VarIndex var) const;
  bool is_constant() const { return factors_.empty(); }

  Monomial operator*(const Monomial& other) const;
  /// Graded order: higher total degree first, then lexicographic in variable index.
  bool operator<(const Monomial& other) const;
  bool operator==(const Monomial& other) const = default;

 private:
  std::vector<std::pair<VarIndex, std::uint32_t>> factors_;
  friend class Polynomial;
};

/// A polynomial: a finite sum of rational multiples of monomials (no zero coefficients stored).
class Polynomial {
 public:
  using Terms = std::map<Monomial, Rational>;

  Polynomial() = default;
  /// The constant c.
  Polynomial(const Rational& c);                   // NOLINT(google-explicit-constructor): constants mix freely
  Polynomial(long c) : Polynomial(Rational(c)) {}  // NOLINT
  /// The polynomial var (a single variable).
  static Polynomial variable(VarIndex var);
  /// coefficient * monomial.
  static Polynomial term(const Rational& coefficient, const Monomial& monomial);

  const Terms& terms() const { return terms_; }
  bool is_zero() const { return terms_.empty(); }
  bool is_constant() const;
  /// The constant term.
  Rational constant_term() const;
  /// The total degree (0 for constants and for the zero polynomial).
  std::uint32_t degree() const;
  /// Sorted indices of the variables that occur.
  std::vector<VarIndex> variables() const;
  /// One more than the largest variable index that occurs (0 for constants).
  VarIndex variable_bound() const;
  std::size_t term_count() const { return terms_.size(); }

  Polynomial operator-() const;
  Polynomial& operator+=(const Polynomial& other);
  Polynomial& operator-=(const Polynomial& other);
  Polynomial& operator*=(const Polynomial& other);
  friend Polynomial operator+(Polynomial a, const Polynomial& b) { return a += b; }
  friend Polynomial operator-(Polynomial a, const Polynomial& b) { return a -= b; }
  friend Polynomial operator*(const Polynomial& a, const Polynomial& b);
  friend bool operator==(const Polynomial& a, const Polynomial& b) { return a.terms_ == b.terms_; }

  /// this^exponent (exponent >= 0; p^0 == 1).
  Polynomial pow(std::uint32_t exponent) const;
  /// Partial derivative with respect to var.
  Polynomial derivative(VarIndex var) const;
  /// Replaces every occurrence of var by value.
  Polynomial substitute(VarIndex var, const Polynomial& value) const;
  /// Replaces all variables at once: variable i becomes values[i] (i < values.size() required for
  /// every variable that occurs).
  Polynomial substitute_all(std::span<const Polynomial> values) const;
  /// Renames variables: variable i becomes new_index[i].
  Polynomial rename(std::span<const VarIndex> new_index) const;

  /// Exact value at a rational point (point[i] is variable i).
  Rational evaluate(std::span<const Rational> point) const;
  /// Double value at a point, term by term (reference evaluation; see CompiledPolynomials).
  double evaluate(std::span<const double> point) const;

  /// Canonical text in the given names, e.g. "x^4 - x^2 + y^2 - 1/100"; parses back to *this.
  std::string to_string(const VariableSet& names) const;

 private:
  void add_term(const Monomial& m, const Rational& c);
  Terms terms_;
};

/// A dense matrix of polynomials, row-major.
struct PolynomialMatrix {
  std::size_t rows{0};
  std::size_t cols{0};
  std::vector<Polynomial> entries;

  PolynomialMatrix() = default;
  PolynomialMatrix(std::size_t r, std::size_t c) : rows(r), cols(c), entries(r * c) {}
  Polynomial& operator()(std::size_t r, std::size_t c) { return entries[r * cols + c]; }
  const Polynomial& operator()(std::size_t r, std::size_t c) const { return entries[r * cols + c]; }
  bool operator==(const PolynomialMatrix& other) const = default;
};

/// The Jacobian d p / d x of a polynomial vector in n_vars variables (rows: polynomials).
PolynomialMatrix jacobian(std::span<const Polynomial> p, std::size_t n_vars);

/// Matrix product A * B.
PolynomialMatrix multiply(const PolynomialMatrix& a, const PolynomialMatrix& b);

/// Matrix-vector product A * v.
std::vector<Polynomial> multiply(const PolynomialMatrix& a, std::span<const Polynomial> v);

/// Transpose.
PolynomialMatrix transpose(const PolynomialMatrix& a);

/// Determinant by fraction-free cofactor expansion along the sparsest row (small matrices only).
Polynomial determinant(const PolynomialMatrix& a);

}  // namespace hybridnav::controller
