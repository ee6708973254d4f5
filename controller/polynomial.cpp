#include "controller/polynomial.hpp"

#include <algorithm>
#include <stdexcept>

namespace hybridnav::controller {

// ---- VariableSet ----

VariableSet::VariableSet(std::vector<std::string> names) : names_(std::move(names)) {}

VariableSet VariableSet::planar() { return VariableSet({"x", "y"}); }

VariableSet VariableSet::agents(std::size_t n_agents) {
  std::vector<std::string> names;
  names.reserve(2 * n_agents);
  for (std::size_t i = 1; i <= n_agents; ++i) {
    // (appending avoids a GCC 12 -Wrestrict false positive on "x" + std::string)
    std::string index = std::to_string(i);
    names.push_back(std::string("x").append(index));
    names.push_back(std::string("y").append(index));
  }
  return VariableSet(std::move(names));
}

long VariableSet::find(std::string_view name) const {
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) return static_cast<long>(i);
  }
  return -1;
}

std::string VariableSet::joined() const {
  std::string out;
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (i) out += ", ";
    out += names_[i];
  }
  return out;
}

// ---- Monomial ----

Monomial Monomial::variable(VarIndex var, std::uint32_t exponent) {
  Monomial m;
  if (exponent > 0) m.factors_.emplace_back(var, exponent);
  return m;
}

std::uint32_t Monomial::degree() const {
  std::uint32_t d = 0;
  for (const auto& f : factors_) d += f.second;
  return d;
}

std::uint32_t Monomial::exponent_of(VarIndex var) const {
  for (const auto& f : factors_) {
    if (f.first == var) return f.second;
  }
  return 0;
}

Monomial Monomial::operator*(const Monomial& other) const {
  Monomial out;
  out.factors_.reserve(factors_.size() + other.factors_.size());
  std::size_t i = 0;
  std::size_t j = 0;
  while (i < factors_.size() || j < other.factors_.size()) {
    if (j == other.factors_.size() || (i < factors_.size() && factors_[i].first < other.factors_[j].first)) {
      out.factors_.push_back(factors_[i++]);
    } else if (i == factors_.size() || other.factors_[j].first < factors_[i].first) {
      out.factors_.push_back(other.factors_[j++]);
    } else {
      out.factors_.emplace_back(factors_[i].first, factors_[i].second + other.factors_[j].second);
      ++i;
      ++j;
    }
  }
  return out;
}

bool Monomial::operator<(const Monomial& other) const {
  const auto da = degree();
  const auto db = other.degree();
  if (da != db) return da > db;
  // Same degree: compare exponent vectors lexicographically, larger exponent of the lowest
  // variable first (x^2 before x*y before y^2).
  std::size_t i = 0;
  while (i < factors_.size() && i < other.factors_.size()) {
    const auto& a = factors_[i];
    const auto& b = other.factors_[i];
    if (a.first != b.first) return a.first < b.first;
    if (a.second != b.second) return a.second > b.second;
    ++i;
  }
  return false;  // same degree and the same prefix: the monomials are equal
}

// ---- Polynomial ----

Polynomial::Polynomial(const Rational& c) {
  if (c != 0) {
    auto it = terms_.emplace(Monomial{}, c).first;
    it->second.canonicalize();  // a Rational built from (num, den) may not be in lowest terms
  }
}

Polynomial Polynomial::variable(VarIndex var) { return term(Rational(1), Monomial::variable(var)); }

Polynomial Polynomial::term(const Rational& coefficient, const Monomial& monomial) {
  Polynomial p;
  if (coefficient != 0) p.terms_.emplace(monomial, coefficient).first->second.canonicalize();
  return p;
}

bool Polynomial::is_constant() const {
  return terms_.empty() || (terms_.size() == 1 && terms_.begin()->first.is_constant());
}

Rational Polynomial::constant_term() const {
  const auto it = terms_.find(Monomial{});
  return it == terms_.end() ? Rational(0) : it->second;
}

std::uint32_t Polynomial::degree() const {
  return terms_.empty() ? 0 : terms_.begin()->first.degree();  // graded order: first is highest
}

std::vector<VarIndex> Polynomial::variables() const {
  std::vector<VarIndex> vars;
  for (const auto& [m, c] : terms_) {
    for (const auto& f : m.factors()) vars.push_back(f.first);
  }
  std::sort(vars.begin(), vars.end());
  vars.erase(std::unique(vars.begin(), vars.end()), vars.end());
  return vars;
}

VarIndex Polynomial::variable_bound() const {
  VarIndex bound = 0;
  for (const auto& [m, c] : terms_) {
    if (!m.factors().empty()) bound = std::max(bound, m.factors().back().first + 1);
  }
  return bound;
}

void Polynomial::add_term(const Monomial& m, const Rational& c) {
  if (c == 0) return;
  auto [it, inserted] = terms_.try_emplace(m, c);
  if (!inserted) {
    it->second += c;
    if (it->second == 0) terms_.erase(it);
  }
}

Polynomial Polynomial::operator-() const {
  Polynomial out(*this);
  for (auto& [m, c] : out.terms_) c = -c;
  return out;
}

Polynomial& Polynomial::operator+=(const Polynomial& other) {
  for (const auto& [m, c] : other.terms_) add_term(m, c);
  return *this;
}

Polynomial& Polynomial::operator-=(const Polynomial& other) {
  for (const auto& [m, c] : other.terms_) add_term(m, -c);
  return *this;
}

Polynomial operator*(const Polynomial& a, const Polynomial& b) {
  Polynomial out;
  for (const auto& [ma, ca] : a.terms_) {
    for (const auto& [mb, cb] : b.terms_) out.add_term(ma * mb, ca * cb);
  }
  return out;
}

Polynomial& Polynomial::operator*=(const Polynomial& other) {
  *this = *this * other;
  return *this;
}

Polynomial Polynomial::pow(std::uint32_t exponent) const {
  Polynomial result(Rational(1));
  Polynomial base(*this);
  while (exponent > 0) {
    if (exponent & 1u) result *= base;
    exponent >>= 1u;
    if (exponent > 0) base *= base;
  }
  return result;
}

Polynomial Polynomial::derivative(VarIndex var) const {
  Polynomial out;
  for (const auto& [m, c] : terms_) {
    const std::uint32_t e = m.exponent_of(var);
    if (e == 0) continue;
    Monomial dm;
    for (const auto& f : m.factors()) {
      if (f.first != var) {
        dm.factors_.push_back(f);
      } else if (f.second > 1) {
        dm.factors_.emplace_back(f.first, f.second - 1);
      }
    }
    out.add_term(dm, c * e);
  }
  return out;
}

Polynomial Polynomial::substitute(VarIndex var, const Polynomial& value) const {
  Polynomial out;
  for (const auto& [m, c] : terms_) {
    Monomial rest;
    std::uint32_t e = 0;
    for (const auto& f : m.factors()) {
      if (f.first == var) {
        e = f.second;
      } else {
        rest.factors_.push_back(f);
      }
    }
    if (e == 0) {
      out.add_term(m, c);
    } else {
      out += term(c, rest) * value.pow(e);
    }
  }
  return out;
}

Polynomial Polynomial::substitute_all(std::span<const Polynomial> values) const {
  Polynomial out;
  for (const auto& [m, c] : terms_) {
    Polynomial t(c);
    for (const auto& f : m.factors()) {
      if (f.first >= values.size()) throw std::out_of_range("substitute_all: variable out of range");
      t *= values[f.first].pow(f.second);
    }
    out += t;
  }
  return out;
}

Polynomial Polynomial::rename(std::span<const VarIndex> new_index) const {
  Polynomial out;
  for (const auto& [m, c] : terms_) {
    Monomial renamed;
    for (const auto& f : m.factors()) {
      if (f.first >= new_index.size()) throw std::out_of_range("rename: variable out of range");
      renamed = renamed * Monomial::variable(new_index[f.first], f.second);
    }
    out.add_term(renamed, c);
  }
  return out;
}

Rational Polynomial::evaluate(std::span<const Rational> point) const {
  Rational sum(0);
  for (const auto& [m, c] : terms_) {
    Rational t(c);
    for (const auto& f : m.factors()) {
      if (f.first >= point.size()) throw std::out_of_range("evaluate: point too short");
      mpq_class p;
      mpz_pow_ui(p.get_num_mpz_t(), point[f.first].get_num_mpz_t(), f.second);
      mpz_pow_ui(p.get_den_mpz_t(), point[f.first].get_den_mpz_t(), f.second);
      t *= p;
    }
    sum += t;
  }
  return sum;
}

double Polynomial::evaluate(std::span<const double> point) const {
  double sum = 0.0;
  for (const auto& [m, c] : terms_) {
    double t = to_double_nearest(c);
    for (const auto& f : m.factors()) {
      if (f.first >= point.size()) throw std::out_of_range("evaluate: point too short");
      for (std::uint32_t k = 0; k < f.second; ++k) t *= point[f.first];
    }
    sum += t;
  }
  return sum;
}

std::string Polynomial::to_string(const VariableSet& names) const {
  if (terms_.empty()) return "0";
  std::string out;
  bool first = true;
  for (const auto& [m, c] : terms_) {
    const bool negative = c < 0;
    const Rational magnitude = abs(c);
    if (first) {
      if (negative) out += "-";
    } else {
      out += negative ? " - " : " + ";
    }
    first = false;
    std::string factors;
    for (const auto& f : m.factors()) {
      if (!factors.empty()) factors += "*";
      factors += names.name(f.first);
      if (f.second > 1) factors.append("^").append(std::to_string(f.second));
    }
    if (factors.empty()) {
      out += controller::to_string(magnitude);
    } else if (magnitude == 1) {
      out += factors;
    } else {
      out += controller::to_string(magnitude) + "*" + factors;
    }
  }
  return out;
}

// ---- matrices ----

PolynomialMatrix jacobian(std::span<const Polynomial> p, std::size_t n_vars) {
  PolynomialMatrix jac(p.size(), n_vars);
  for (std::size_t r = 0; r < p.size(); ++r) {
    for (VarIndex v : p[r].variables()) {
      if (v >= n_vars) throw std::out_of_range("jacobian: variable out of range");
      jac(r, v) = p[r].derivative(v);
    }
  }
  return jac;
}

PolynomialMatrix multiply(const PolynomialMatrix& a, const PolynomialMatrix& b) {
  if (a.cols != b.rows) throw std::invalid_argument("multiply: dimension mismatch");
  // The nonzero columns of each row of b, so that sparse products (J W J^T of a large team) visit
  // only their nonzero terms; the sums are exact, so the order does not matter.
  std::vector<std::vector<std::size_t>> b_nonzero(b.rows);
  for (std::size_t k = 0; k < b.rows; ++k) {
    for (std::size_t j = 0; j < b.cols; ++j) {
      if (!b(k, j).is_zero()) b_nonzero[k].push_back(j);
    }
  }
  PolynomialMatrix out(a.rows, b.cols);
  for (std::size_t i = 0; i < a.rows; ++i) {
    for (std::size_t k = 0; k < a.cols; ++k) {
      const Polynomial& aik = a(i, k);
      if (aik.is_zero()) continue;
      for (std::size_t j : b_nonzero[k]) out(i, j) += aik * b(k, j);
    }
  }
  return out;
}

std::vector<Polynomial> multiply(const PolynomialMatrix& a, std::span<const Polynomial> v) {
  if (a.cols != v.size()) throw std::invalid_argument("multiply: dimension mismatch");
  std::vector<std::size_t> nonzero;  // only v's nonzero entries are visited (a column of g: a few)
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (!v[k].is_zero()) nonzero.push_back(k);
  }
  std::vector<Polynomial> out(a.rows);
  for (std::size_t i = 0; i < a.rows; ++i) {
    for (std::size_t k : nonzero) {
      if (!a(i, k).is_zero()) out[i] += a(i, k) * v[k];
    }
  }
  return out;
}

PolynomialMatrix transpose(const PolynomialMatrix& a) {
  PolynomialMatrix out(a.cols, a.rows);
  for (std::size_t i = 0; i < a.rows; ++i) {
    for (std::size_t j = 0; j < a.cols; ++j) out(j, i) = a(i, j);
  }
  return out;
}

Polynomial determinant(const PolynomialMatrix& a) {
  if (a.rows != a.cols) throw std::invalid_argument("determinant: matrix is not square");
  const std::size_t n = a.rows;
  if (n == 0) return Polynomial(Rational(1));
  if (n == 1) return a(0, 0);
  // Expand along the row with the most zeros.
  std::size_t best_row = 0;
  std::size_t best_zeros = 0;
  for (std::size_t r = 0; r < n; ++r) {
    std::size_t zeros = 0;
    for (std::size_t c = 0; c < n; ++c) zeros += a(r, c).is_zero() ? 1 : 0;
    if (zeros > best_zeros || r == 0) {
      best_zeros = zeros;
      best_row = r;
    }
  }
  Polynomial det;
  for (std::size_t c = 0; c < n; ++c) {
    if (a(best_row, c).is_zero()) continue;
    PolynomialMatrix minor(n - 1, n - 1);
    for (std::size_t r = 0, mr = 0; r < n; ++r) {
      if (r == best_row) continue;
      for (std::size_t cc = 0, mc = 0; cc < n; ++cc) {
        if (cc == c) continue;
        minor(mr, mc++) = a(r, cc);
      }
      ++mr;
    }
    Polynomial term = a(best_row, c) * determinant(minor);
    if ((best_row + c) % 2 == 1) {
      det -= term;
    } else {
      det += term;
    }
  }
  return det;
}

}  // namespace hybridnav::controller
