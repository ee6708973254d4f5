#pragma once
// Exact rational numbers (GMP) and their conversions to and from text and doubles.

#include <gmpxx.h>

#include <optional>
#include <string>
#include <string_view>

namespace hybridnav::controller {

using Rational = mpq_class;

/// Parses an unsigned decimal literal exactly: "3", "0.25", ".5", "1e-2", "2.5E+3" (0.25 is 1/4).
/// Returns nullopt when the text is not such a literal or its decimal exponent exceeds max_exponent.
std::optional<Rational> parse_decimal(std::string_view text, long max_exponent = 4000);

/// The double nearest to q (ties to even), unlike mpq_get_d which truncates.
double to_double_nearest(const Rational& q);

/// Exact rational value of a finite double.
Rational from_double(double d);

/// Canonical text of q: "3", "-1/4".
std::string to_string(const Rational& q);

}  // namespace hybridnav::controller
