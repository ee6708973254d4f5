#pragma once
// Numbers as text, one way for the whole project: the shortest decimal text that reads back to the
// same double (files, keys, values quoted in messages), or a few significant digits (figures in
// prose, e.g. "2.3e+04"). render/ has its own tick labels (it includes no other layer).

#include <string>

namespace hybridnav::controller {

/// The shortest text that reads back to exactly v ("0.1", "5.0000001", "1e-07", "-0", "inf", "nan").
std::string shortest_text(double v);

/// v with at most `digits` significant digits, as printf's %g ("0.000123", "1.23e+06"); digits >= 1.
std::string significant_text(double v, int digits);

/// e^log_value as shortest_text, or as "e^<log_value>" where e^log_value is outside a double's
/// range (|log_value| >= 700: a product barrier's b at 50 robots is e^2284).
std::string exp_text(double log_value);

/// v with exactly `decimals` digits after the point, as printf's %.*f ("12.5" for 12.5, 1).
std::string fixed_text(double v, int decimals);

}  // namespace hybridnav::controller
