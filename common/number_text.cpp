#include "common/number_text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace hybridnav::common {

std::string shortest_text(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string exp_text(double log_value) {
  if (std::abs(log_value) < 700.0) return shortest_text(std::exp(log_value));
  return "e^" + shortest_text(log_value);
}

std::string significant_text(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", std::clamp(digits, 1, 17), v);
  return buf;
}

std::string distance_text(double metres) {
  if (std::fabs(metres) < 1.0) return significant_text(1000.0 * metres, 3) + " mm";
  return significant_text(metres, 3) + " m";
}

std::string fixed_text(double v, int decimals) {
  char buf[352];  // DBL_MAX with 17 decimals fits
  std::snprintf(buf, sizeof buf, "%.*f", std::clamp(decimals, 0, 17), v);
  return buf;
}

std::string yaml_float_text(double v) {
  std::string s = shortest_text(v);
  // Keep a decimal point or exponent so YAML readers see a float, not an int.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string run_file_number(double v) {
  if (!std::isfinite(v)) throw std::runtime_error("refusing to write a non-finite number to a run file");
  if (v == 0.0) return "0";  // also -0
  return shortest_text(v);
}

}  // namespace hybridnav::common
