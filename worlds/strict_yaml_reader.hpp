#pragma once
// The strict YAML reader under the scenario loader: typed reads of map entries that report every
// unknown, missing, mistyped or duplicate key and every value out of range as a located
// diagnostic, and remember where each key path was written (in the file or by --set). Used only
// inside worlds/ (the one place YAML is read).

#include "common/number_text.hpp"

#include "controller/polynomial_parser.hpp"
#include "worlds/scenario.hpp"
#include "worlds/scenario_diagnostics.hpp"
#include "worlds/scenario_overrides.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hybridnav::worlds {

/// Offset of the first byte that is not part of a valid UTF-8 sequence, or npos.
std::size_t first_invalid_utf8(std::string_view text);
/// Two lower-case hex digits of a byte.
std::string hex_byte(unsigned v);
/// " (did you mean 'x'?)" for a close match, else " (allowed: a, b, c)".
std::string did_you_mean(std::string_view key, const std::vector<std::string_view>& allowed);
/// "path.key" (or "key" at the top).
std::string child_path(const std::string& path, std::string_view key);
/// "path[i]" with i counting from 1 (index0 counts from 0).
std::string item_path(const std::string& path, std::size_t index0);
/// What a node is, for messages: "'text'", "a list", "a map", "nothing (null)".
std::string type_name(const YAML::Node& n);

/// Size bounds of one polynomial of a scenario (docs/scenarios.md, "Limits").
inline constexpr std::size_t kMaxPolynomialTerms = 2000;
inline constexpr std::uint32_t kMaxPolynomialDegree = 32;
/// Largest scenario file read (bytes).
inline constexpr std::uintmax_t kMaxScenarioFileBytes = 16u << 20;

/// A simple range rule of a number (the field tables carry general ranges).
struct NumberRule {
  enum class Kind { Any, Positive, NonNegative, Fraction01Open, AtLeastOne };
  Kind kind{Kind::Any};
};

using Keys = std::vector<std::string_view>;

/// Reads one scenario's YAML tree strictly, collecting diagnostics and key locations.
class StrictYamlReader {
 public:
  StrictYamlReader(std::string file, std::string_view text, std::vector<ScenarioDiagnostic>& diags,
                   std::map<std::string, SourceLocation>& locations, std::vector<ScenarioOverride> overrides = {})
      : file_(std::move(file)), text_(text), diags_(diags), locations_(locations), overrides_(std::move(overrides)) {}

  /// The last --set override that wrote below key path (path itself a map it created), or nullptr.
  const ScenarioOverride* override_below(const std::string& path) const {
    for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it) {
      const std::string& k = it->key_path;
      if (path.empty() || (k.size() > path.size() && k.compare(0, path.size(), path) == 0 &&
                           (k[path.size()] == '.' || k[path.size()] == '['))) {
        return &*it;
      }
    }
    return nullptr;
  }

  /// The --set override that wrote key path (or a parent of it), or nullptr.
  const ScenarioOverride* override_for(const std::string& path) const {
    for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it) {
      const std::string& k = it->key_path;
      if (path == k || (path.size() > k.size() && path.compare(0, k.size(), k) == 0 &&
                        (path[k.size()] == '.' || path[k.size()] == '['))) {
        return &*it;
      }
    }
    return nullptr;
  }

  SourceLocation loc(const YAML::Node& n) const {
    const YAML::Mark m = n.Mark();
    if (m.is_null() || m.line < 0) return SourceLocation{file_, 0, 0};
    return SourceLocation{file_, m.line + 1, m.column + 1};
  }

  void error(const SourceLocation& at, const std::string& path, const std::string& message,
             const std::string& detail = "") {
    if (diags_.size() >= kMaxDiagnostics) return;
    // A value written by --set is located at the override, not at a line of the file; so is a
    // map that only an override created (it has no place in the file).
    const ScenarioOverride* o = override_for(path);
    if (o == nullptr && at.line == 0 && at.file == file_) o = override_below(path);
    if (o != nullptr) {
      diags_.push_back(ScenarioDiagnostic{override_location(*o), path, message, ""});
    } else if (at.line == 0 && at.file == file_) {
      diags_.push_back(ScenarioDiagnostic{SourceLocation{file_, 1, 1}, path, message, detail});
    } else {
      diags_.push_back(ScenarioDiagnostic{at, path, message, detail});
    }
    if (diags_.size() == kMaxDiagnostics) {
      diags_.push_back(ScenarioDiagnostic{at, "", "too many errors; stopping here", ""});
    }
  }
  void error(const YAML::Node& at, const std::string& path, const std::string& message,
             const std::string& detail = "") {
    error(loc(at), path, message, detail);
  }

  void remember(const std::string& path, const YAML::Node& n) {
    const ScenarioOverride* o = override_for(path);
    locations_[path] = o != nullptr ? override_location(*o) : loc(n);
  }
  /// Where a remembered key path was written (the file alone when unknown).
  SourceLocation location(const std::string& path) const {
    const auto it = locations_.find(path);
    return it != locations_.end() ? it->second : SourceLocation{file_, 0, 0};
  }

  /// Checks that node is a map and that its keys are allowed and unique.
  bool check_map(const YAML::Node& node, const std::string& path, const std::vector<std::string_view>& allowed) {
    if (!node.IsMap()) {
      error(node, path, "expected a map of keys, got " + type_name(node));
      return false;
    }
    std::map<std::string, int> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar()) {
        error(key, path, "keys must be plain names, got " + type_name(key));
        continue;
      }
      const std::string& k = key.Scalar();
      const auto [pos, inserted] = seen.emplace(k, loc(key).line);
      if (!inserted) {
        error(key, child_path(path, k),
              "duplicate key '" + k + "' (first written at line " + std::to_string(pos->second) + ")");
      }
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
        error(key, child_path(path, k), "unknown key '" + k + "'" + did_you_mean(k, allowed));
      }
    }
    remember(path, node);
    return true;
  }

  static YAML::Node get(const YAML::Node& map, std::string_view key) {
    for (auto it = map.begin(); it != map.end(); ++it) {
      if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
    }
    return YAML::Node(YAML::NodeType::Undefined);
  }

  bool present(const YAML::Node& map, std::string_view key) const { return get(map, key).IsDefined(); }

  void require(const YAML::Node& map, const std::string& path, std::string_view key) {
    if (!present(map, key)) error(map, path, "missing required key '" + std::string(key) + "'");
  }

  bool is_quoted(const YAML::Node& n) const {
    if (n.Tag() != "!") return false;
    const YAML::Mark m = n.Mark();
    if (m.is_null() || m.pos < 0 || static_cast<std::size_t>(m.pos) >= text_.size()) return true;
    const char c = text_[static_cast<std::size_t>(m.pos)];
    return c == '"' || c == '\'';
  }

  // Column offset (0-based) from the node's mark to the first character of its text, or -1 when
  // the text does not map one-to-one onto the source line (block scalars, overrides).
  int text_offset(const YAML::Node& n) const {
    const YAML::Mark m = n.Mark();
    if (m.is_null() || m.pos < 0 || static_cast<std::size_t>(m.pos) >= text_.size()) return -1;
    const char c = text_[static_cast<std::size_t>(m.pos)];
    if (c == '|' || c == '>') return -1;
    if (n.Scalar().find('\n') != std::string::npos) return -1;
    return (c == '"' || c == '\'') ? 1 : 0;
  }

  std::optional<double> parse_double(const YAML::Node& n, const std::string& path) {
    if (!n.IsScalar() || is_quoted(n)) {
      error(n, path, "expected a number, got " + (n.IsScalar() ? "the string '" + n.Scalar() + "'" : type_name(n)));
      return std::nullopt;
    }
    std::string s = n.Scalar();
    if (!s.empty() && s[0] == '+') s.erase(0, 1);
    double v = 0.0;
    const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || res.ec == std::errc::invalid_argument || res.ptr != s.data() + s.size() ||
        s.find_first_of("xXpP") != std::string::npos) {
      error(n, path, "expected a number, got '" + n.Scalar() + "'");
      return std::nullopt;
    }
    if (res.ec == std::errc::result_out_of_range || !std::isfinite(v)) {
      error(n, path, "number '" + n.Scalar() + "' is out of the range of a double");
      return std::nullopt;
    }
    return v;
  }

  bool check_rule(const YAML::Node& n, const std::string& path, double v, NumberRule rule) {
    switch (rule.kind) {
      case NumberRule::Kind::Any:
        return true;
      case NumberRule::Kind::Positive:
        if (v > 0) return true;
        error(n, path, "must be positive, got " + common::yaml_float_text(v));
        return false;
      case NumberRule::Kind::NonNegative:
        if (v >= 0) return true;
        error(n, path, "must not be negative, got " + common::yaml_float_text(v));
        return false;
      case NumberRule::Kind::Fraction01Open:
        if (v > 0 && v < 1) return true;
        error(n, path, "must lie strictly between 0 and 1, got " + common::yaml_float_text(v));
        return false;
      case NumberRule::Kind::AtLeastOne:
        if (v >= 1) return true;
        error(n, path, "must be at least 1, got " + common::yaml_float_text(v));
        return false;
    }
    return true;
  }

  /// Reads map[key] as a number into out when present.
  bool number(const YAML::Node& map, const std::string& path, std::string_view key, double& out, NumberRule rule = {}) {
    const YAML::Node n = get(map, key);
    if (!n.IsDefined()) return false;
    const std::string p = child_path(path, key);
    remember(p, n);
    const auto v = parse_double(n, p);
    if (!v || !check_rule(n, p, *v, rule)) return false;
    out = *v;
    return true;
  }

  bool integer(const YAML::Node& map, const std::string& path, std::string_view key, long long& out,
               long long min_value, long long max_value) {
    const YAML::Node n = get(map, key);
    if (!n.IsDefined()) return false;
    const std::string p = child_path(path, key);
    remember(p, n);
    if (!n.IsScalar() || is_quoted(n)) {
      error(n, p, "expected an integer, got " + type_name(n));
      return false;
    }
    const std::string& s = n.Scalar();
    long long v = 0;
    const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size()) {
      error(n, p, "expected an integer, got '" + s + "'");
      return false;
    }
    if (v < min_value || v > max_value) {
      error(n, p, "must be between " + std::to_string(min_value) + " and " + std::to_string(max_value) + ", got " + s);
      return false;
    }
    out = v;
    return true;
  }

  bool integer(const YAML::Node& map, const std::string& path, std::string_view key, int& out, int min_value,
               int max_value) {
    long long v = out;
    if (!integer(map, path, key, v, min_value, max_value)) return false;
    out = static_cast<int>(v);
    return true;
  }

  bool unsigned64(const YAML::Node& map, const std::string& path, std::string_view key, std::uint64_t& out) {
    const YAML::Node n = get(map, key);
    if (!n.IsDefined()) return false;
    const std::string p = child_path(path, key);
    remember(p, n);
    if (!n.IsScalar() || is_quoted(n)) {
      error(n, p, "expected a non-negative integer, got " + type_name(n));
      return false;
    }
    const std::string& s = n.Scalar();
    std::uint64_t v = 0;
    const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size()) {
      error(n, p, "expected a non-negative integer below 2^64, got '" + s + "'");
      return false;
    }
    out = v;
    return true;
  }

  bool boolean(const YAML::Node& map, const std::string& path, std::string_view key, bool& out) {
    const YAML::Node n = get(map, key);
    if (!n.IsDefined()) return false;
    const std::string p = child_path(path, key);
    remember(p, n);
    if (n.IsScalar() && !is_quoted(n) && (n.Scalar() == "true" || n.Scalar() == "false")) {
      out = n.Scalar() == "true";
      return true;
    }
    error(n, p, "expected true or false, got " + type_name(n));
    return false;
  }

  /// A text of at most max_bytes bytes (0: any), with one_line no control characters.
  bool string(const YAML::Node& map, const std::string& path, std::string_view key, std::string& out,
              std::size_t max_bytes = 0, bool one_line = false) {
    const YAML::Node n = get(map, key);
    if (!n.IsDefined()) return false;
    const std::string p = child_path(path, key);
    remember(p, n);
    if (!n.IsScalar()) {
      error(n, p, "expected text, got " + type_name(n));
      return false;
    }
    const std::string& text = n.Scalar();
    if (max_bytes > 0 && text.size() > max_bytes) {
      error(n, p,
            "is " + std::to_string(text.size()) + " bytes long; at most " + std::to_string(max_bytes) + " are allowed");
      return false;
    }
    if (one_line && std::any_of(text.begin(), text.end(),
                                [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; })) {
      error(n, p, "holds a line break or another control character; a name is one line");
      return false;
    }
    out = text;
    return true;
  }

  /// One of the given words.
  template <class E>
  bool choice(const YAML::Node& map, const std::string& path, std::string_view key, E& out,
              const std::vector<std::pair<std::string_view, E>>& options) {
    const YAML::Node n = get(map, key);
    if (!n.IsDefined()) return false;
    const std::string p = child_path(path, key);
    remember(p, n);
    std::vector<std::string_view> names;
    for (const auto& o : options) names.push_back(o.first);
    if (n.IsScalar()) {
      for (const auto& o : options) {
        if (n.Scalar() == o.first) {
          out = o.second;
          return true;
        }
      }
      error(n, p, "unknown value '" + n.Scalar() + "'" + did_you_mean(n.Scalar(), names));
      return false;
    }
    error(n, p, "expected one of the words" + did_you_mean("", names) + ", got " + type_name(n));
    return false;
  }

  /// An angle: a number, or an expression of pi such as "pi/2", "-3*pi/4", "1.5*pi".
  bool angle(const YAML::Node& map, const std::string& path, std::string_view key, double& out) {
    const YAML::Node n = get(map, key);
    if (!n.IsDefined()) return false;
    const std::string p = child_path(path, key);
    remember(p, n);
    if (n.IsScalar() && n.Scalar().find("pi") != std::string::npos) {
      const auto v = parse_pi_expression(n.Scalar());
      if (v && !std::isfinite(*v)) {
        error(n, p, "angle '" + n.Scalar() + "' is not a finite number");
        return false;
      }
      if (v) {
        out = *v;
        return true;
      }
      error(n, p,
            "expected an angle in radians, a number or a multiple of pi like 'pi/2' or '-3*pi/4', got '" + n.Scalar() +
                "'");
      return false;
    }
    const auto v = parse_double(n, p);
    if (!v) return false;
    out = *v;
    return true;
  }

  static std::optional<double> parse_pi_expression(std::string s) {
    s.erase(std::remove_if(s.begin(), s.end(), [](unsigned char c) { return std::isspace(c); }), s.end());
    double sign = 1.0;
    std::size_t i = 0;
    if (i < s.size() && (s[i] == '-' || s[i] == '+')) sign = s[i++] == '-' ? -1.0 : 1.0;
    double factor = 1.0;
    const auto pi_pos = s.find("pi", i);
    if (pi_pos == std::string::npos) return std::nullopt;
    if (pi_pos > i) {
      if (s[pi_pos - 1] != '*') return std::nullopt;
      const std::string num = s.substr(i, pi_pos - 1 - i);
      const auto res = std::from_chars(num.data(), num.data() + num.size(), factor);
      if (num.empty() || res.ec != std::errc() || res.ptr != num.data() + num.size()) return std::nullopt;
    }
    std::size_t j = pi_pos + 2;
    double divisor = 1.0;
    if (j < s.size()) {
      if (s[j] != '/') return std::nullopt;
      const std::string num = s.substr(j + 1);
      const auto res = std::from_chars(num.data(), num.data() + num.size(), divisor);
      if (num.empty() || res.ec != std::errc() || res.ptr != num.data() + num.size() || divisor == 0) {
        return std::nullopt;
      }
    }
    return sign * factor * M_PI / divisor;
  }

  /// A polynomial in the given variables; syntax errors get a caret inside the YAML value.
  std::optional<PolynomialText> polynomial(const YAML::Node& n, const std::string& path,
                                           const controller::VariableSet& vars) {
    remember(path, n);
    if (!n.IsScalar()) {
      error(n, path, "expected a polynomial (text), got " + type_name(n));
      return std::nullopt;
    }
    const std::string text = n.Scalar();
    try {
      PolynomialText out{text, controller::parse_polynomial(text, vars)};
      if (!check_polynomial_size(n, path, out)) return std::nullopt;
      return out;
    } catch (const controller::PolynomialParseError& e) {
      SourceLocation at = loc(n);
      const int offset = text_offset(n);
      std::string detail;
      if (offset >= 0 && at.line > 0 && override_for(path) == nullptr) {
        at.column += offset + static_cast<int>(e.column()) - 1;
        // Show the source line with the caret under the offending character.
        detail = source_line(at.line) + "\n" + std::string(static_cast<std::size_t>(at.column - 1), ' ') + "^";
      } else {
        detail = e.caret_lines("  ") + "\n  (at column " + std::to_string(e.column()) + " of the expression)";
      }
      error(at, path, e.reason(), detail);
      return std::nullopt;
    } catch (const std::exception& e) {
      error(n, path, std::string("cannot read polynomial: ") + e.what());
      return std::nullopt;
    }
  }

  /// Bounds on a polynomial's size that keep the exact design (Algorithm 1) and the double
  /// evaluation of the controller in reach: terms, total degree, coefficients within double range.
  bool check_polynomial_size(const YAML::Node& n, const std::string& path, const PolynomialText& p) {
    if (p.polynomial.term_count() > kMaxPolynomialTerms) {
      error(n, path,
            "polynomial '" + abbreviated(p.text) + "' has " + std::to_string(p.polynomial.term_count()) +
                " terms once expanded; at most " + std::to_string(kMaxPolynomialTerms) + " are supported");
      return false;
    }
    if (p.polynomial.degree() > kMaxPolynomialDegree) {
      error(n, path,
            "polynomial '" + abbreviated(p.text) + "' has total degree " + std::to_string(p.polynomial.degree()) +
                "; at most " + std::to_string(kMaxPolynomialDegree) + " is supported");
      return false;
    }
    for (const auto& [m, c] : p.polynomial.terms()) {
      const double d = controller::to_double_nearest(c);
      if (!std::isfinite(d)) {
        error(n, path,
              "polynomial '" + abbreviated(p.text) + "' has a coefficient beyond the range of a double (" +
                  "about 1.8e308); the controller evaluates it in double precision");
        return false;
      }
    }
    return true;
  }

  static std::string abbreviated(const std::string& text) {
    return text.size() <= 60 ? text : text.substr(0, 57) + "...";
  }

  /// An exact rational constant: a number or a fraction like "1/4".
  std::optional<controller::Rational> rational(const YAML::Node& n, const std::string& path) {
    auto p = polynomial(n, path, controller::VariableSet());
    if (!p) return std::nullopt;
    return p->polynomial.constant_term();
  }

  std::string source_line(int line1) const {
    std::size_t start = 0;
    for (int l = 1; l < line1 && start < text_.size(); ++l) {
      const auto nl = text_.find('\n', start);
      if (nl == std::string_view::npos) return "";
      start = nl + 1;
    }
    const auto end = text_.find('\n', start);
    return std::string(text_.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
  }

  /// The elements of a list node; reports non-lists.
  bool check_list(const YAML::Node& n, const std::string& path) {
    remember(path, n);
    if (n.IsSequence()) return true;
    error(n, path, "expected a list, got " + type_name(n));
    return false;
  }

  const std::string& file() const { return file_; }
  /// Whether a key path was written (in the file or by --set).
  bool knows(const std::string& path) const { return locations_.count(path) > 0; }
  /// Whether no more errors are recorded.
  bool full() const { return diags_.size() >= kMaxDiagnostics; }
  bool has_errors() const { return !diags_.empty(); }
  /// Number of errors recorded so far.
  std::size_t error_count() const { return diags_.size(); }

 private:
  static SourceLocation override_location(const ScenarioOverride& o) {
    return SourceLocation{"--set '" + o.key_path + "=" + o.value + "'", 0, 0};
  }

  static constexpr std::size_t kMaxDiagnostics = 200;
  std::string file_;
  std::string_view text_;
  std::vector<ScenarioDiagnostic>& diags_;
  std::map<std::string, SourceLocation>& locations_;
  std::vector<ScenarioOverride> overrides_;
};

}  // namespace hybridnav::worlds
