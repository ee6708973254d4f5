#pragma once
// Numbers as text, one way for the whole project: the shortest decimal text that reads back to the
// same double (files, keys, values quoted in messages), its two forms for files (a YAML float,
// a run file's number), or a few significant digits (figures in prose, e.g. "2.3e+04").

#include <string>

namespace hybridnav::common {

/// The shortest text that reads back to exactly v ("0.1", "5.0000001", "1e-07", "-0", "inf", "nan").
std::string shortest_text(double v);

/// v with at most `digits` significant digits, as printf's %g ("0.000123", "1.23e+06"); digits >= 1.
std::string significant_text(double v, int digits);

/// A length for a person to read, with three significant digits: millimetres below a metre
/// ("11.5 mm", "0.25 mm"), metres above ("1.41 m").
std::string distance_text(double metres);

/// e^log_value as shortest_text, or as "e^<log_value>" where e^log_value is outside a double's
/// range (|log_value| >= 700: a product barrier's b at 50 robots is e^2284).
std::string exp_text(double log_value);

/// v with exactly `decimals` digits after the point, as printf's %.*f ("12.5" for 12.5, 1).
std::string fixed_text(double v, int decimals);

/// shortest_text kept a float for YAML readers: a decimal point or exponent is added to an
/// integer ("1.0", "0.25", "1e+20", "inf") (scenario files, their messages).
std::string yaml_float_text(double v);

/// A number in a run file (CSV, events, JSON text): shortest_text, and "0" for -0. Throws
/// std::runtime_error for a non-finite v (a run file never holds one).
std::string run_file_number(double v);

}  // namespace hybridnav::common
