#pragma once
// Parser for the polynomials scenario authors write: "x^4 - x^2 + y^2 - 1/100", "(x1 - x2)^2 - 0.25".

#include "controller/polynomial.hpp"

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace hybridnav::controller {

/// A syntax error in a polynomial expression, with the 1-based column where it was found.
class PolynomialParseError : public std::runtime_error {
 public:
  PolynomialParseError(std::string expression, std::size_t column, std::string reason);

  const std::string& expression() const { return expression_; }
  /// 1-based column in the expression (expression.size() + 1 means "at the end").
  std::size_t column() const { return column_; }
  /// What went wrong, without the position: "unexpected ')'", "unknown variable 'z' (known: x, y)".
  const std::string& reason() const { return reason_; }
  /// The expression and a caret line under the column, each line prefixed by indent.
  std::string caret_lines(std::string_view indent = "  ") const;

 private:
  std::string expression_;
  std::size_t column_;
  std::string reason_;
};

/// Bounds that keep hostile input from exhausting time or memory.
struct PolynomialParseLimits {
  std::uint32_t max_exponent{64};           ///< largest allowed exponent after '^'
  std::size_t max_term_products{4000000};   ///< largest term-by-term product count of one multiply
  std::size_t max_nesting{128};             ///< deepest allowed nesting of parentheses and signs
  std::size_t max_length{65536};            ///< longest accepted expression, in characters
  std::size_t max_coefficient_bits{16384};  ///< largest numerator or denominator of a coefficient, in bits
  /// Largest work of all the expression's products together: each product's term products times
  /// ((64 + the operands' coefficient bits) / 64)^2, the cost of exact rational arithmetic in 64-bit
  /// words (1e7: about 1 s; (1/3 - (1/7 - x)^64*x)^32 took 190 s, issue 27).
  double max_expansion_work{1e7};
};

/// The largest numerator or denominator among p's coefficients, in bits (0 for the zero polynomial).
std::size_t coefficient_bits(const Polynomial& p);

/// Parses text as a polynomial in the given variables. Grammar: + - * / ^, parentheses, unary
/// minus; decimals and scientific notation are read exactly; '/' divides by a nonzero constant;
/// '^' takes a non-negative integer literal. Throws PolynomialParseError.
Polynomial parse_polynomial(std::string_view text, const VariableSet& vars, const PolynomialParseLimits& limits = {});

}  // namespace hybridnav::controller
