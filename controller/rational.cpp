#include "controller/rational.hpp"

#include <cctype>
#include <cmath>
#include <limits>

namespace hybridnav::controller {

std::optional<Rational> parse_decimal(std::string_view text, long max_exponent) {
  std::size_t i = 0;
  const std::size_t n = text.size();
  std::string digits;
  long fraction_digits = 0;
  bool any_digit = false;
  while (i < n && std::isdigit(static_cast<unsigned char>(text[i]))) {
    digits.push_back(text[i++]);
    any_digit = true;
  }
  if (i < n && text[i] == '.') {
    ++i;
    while (i < n && std::isdigit(static_cast<unsigned char>(text[i]))) {
      digits.push_back(text[i++]);
      ++fraction_digits;
      any_digit = true;
    }
  }
  if (!any_digit) return std::nullopt;
  long exponent = 0;
  if (i < n && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    bool negative = false;
    if (i < n && (text[i] == '+' || text[i] == '-')) negative = text[i++] == '-';
    if (i >= n || !std::isdigit(static_cast<unsigned char>(text[i]))) return std::nullopt;
    while (i < n && std::isdigit(static_cast<unsigned char>(text[i]))) {
      exponent = exponent * 10 + (text[i++] - '0');
      if (exponent > max_exponent) return std::nullopt;
    }
    if (negative) exponent = -exponent;
  }
  if (i != n) return std::nullopt;
  const long scale = exponent - fraction_digits;
  if (scale > max_exponent || scale < -max_exponent - static_cast<long>(digits.size())) {
    return std::nullopt;
  }
  mpz_class mantissa(digits, 10);
  mpz_class power;
  mpz_ui_pow_ui(power.get_mpz_t(), 10, static_cast<unsigned long>(scale >= 0 ? scale : -scale));
  Rational q;
  if (scale >= 0) {
    q = Rational(mantissa * power);
  } else {
    q = Rational(mantissa, power);
    q.canonicalize();
  }
  return q;
}

Rational from_double(double d) {
  Rational q(d);  // exact: a double is a dyadic rational
  return q;
}

double to_double_nearest(const Rational& q) {
  double d = q.get_d();  // truncated towards zero
  if (!std::isfinite(d)) return d;
  const double away =
      std::nextafter(d, q >= 0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity());
  if (!std::isfinite(away)) return d;
  const Rational err_d = abs(q - from_double(d));
  const Rational err_away = abs(from_double(away) - q);
  if (err_away < err_d) return away;
  if (err_away == err_d) {
    // Tie: the even mantissa.
    int e = 0;
    const double m = std::frexp(d, &e);
    const auto bits = static_cast<long long>(std::ldexp(m, 53));
    return (bits % 2 == 0) ? d : away;
  }
  return d;
}

std::string to_string(const Rational& q) { return q.get_str(10); }

}  // namespace hybridnav::controller
