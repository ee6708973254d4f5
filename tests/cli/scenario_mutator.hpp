#pragma once
// Seeded mutants of scenario files for the fuzzing test (test_hostile_input.cpp) and the long
// fuzzing run (scripts/fuzz.sh mutants, fuzz_validate.cpp): hostile numbers, angles and polynomials,
// deleted, doubled and swapped lines, stray bytes, truncation and --set overrides. Each mutant is
// validated as `hybridnav validate` does (load, build the controller, check the physics world).

#include "engine/controller_setup.hpp"
#include "engine/physics_run.hpp"
#include "robots/physics_world.hpp"
#include "test_files.hpp"
#include "worlds/scenario_loader.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace hybridnav::fuzz {

/// One mutant: the YAML text, the --set overrides and what was done to it.
struct Mutant {
  std::string text;
  std::vector<worlds::ScenarioOverride> overrides;
  std::string what;  ///< the mutations applied, for the report
};

/// The paper scenarios' texts (scenarios/paper/*.yaml under source_dir), sorted by name.
inline std::vector<std::pair<std::string, std::string>> paper_scenarios(const std::filesystem::path& source_dir) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& e : std::filesystem::directory_iterator(source_dir / "scenarios" / "paper")) {
    if (e.path().extension() != ".yaml") continue;
    out.emplace_back(e.path().filename().string(), test::read_text(e.path()));
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// Makes mutants of the given texts from one seed (std::mt19937_64; the same seed, the same mutants).
class ScenarioMutator {
 public:
  ScenarioMutator(std::vector<std::pair<std::string, std::string>> bases, std::uint64_t seed)
      : bases_(std::move(bases)), rng_(seed) {}

  Mutant next() {
    const auto& [name, text] = bases_[pick(bases_.size())];
    Mutant m{text, {}, name};
    const std::size_t count = 1 + pick(3);
    for (std::size_t k = 0; k < count; ++k) mutate(m);
    return m;
  }

 private:
  std::size_t pick(std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }

  static std::vector<std::string> split_lines(const std::string& t) {
    std::vector<std::string> lines;
    std::string cur;
    for (char c : t) {
      if (c == '\n') {
        lines.push_back(cur);
        cur.clear();
      } else {
        cur.push_back(c);
      }
    }
    if (!cur.empty()) lines.push_back(cur);
    return lines;
  }
  static std::string join_lines(const std::vector<std::string>& lines) {
    std::string t;
    for (const auto& l : lines) t += l + "\n";
    return t;
  }

  // Start and length of every number in the text (digits with an optional sign, point, exponent).
  static std::vector<std::pair<std::size_t, std::size_t>> numbers(const std::string& t) {
    std::vector<std::pair<std::size_t, std::size_t>> out;
    for (std::size_t i = 0; i < t.size();) {
      const bool starts = std::isdigit(static_cast<unsigned char>(t[i])) &&
                          (i == 0 || !std::isalnum(static_cast<unsigned char>(t[i - 1])));
      if (!starts) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < t.size() && (std::isdigit(static_cast<unsigned char>(t[j])) || t[j] == '.' || t[j] == 'e' ||
                              t[j] == 'E' || ((t[j] == '-' || t[j] == '+') && (t[j - 1] == 'e' || t[j - 1] == 'E')))) {
        ++j;
      }
      out.emplace_back(i, j - i);
      i = j;
    }
    return out;
  }

  // Start and length of the contents of every double-quoted string (polynomials, names).
  static std::vector<std::pair<std::size_t, std::size_t>> quoted(const std::string& t) {
    std::vector<std::pair<std::size_t, std::size_t>> out;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] != '"') continue;
      const std::size_t j = t.find('"', i + 1);
      if (j == std::string::npos) break;
      out.emplace_back(i + 1, j - i - 1);
      i = j;
    }
    return out;
  }

  // Key paths of the scalars in a flat walk of the text's "key: value" lines (for overrides).
  static std::vector<std::string> keys(const std::string& t) {
    std::vector<std::string> out;
    std::vector<std::pair<std::size_t, std::string>> stack;  // indent, key
    for (const auto& line : split_lines(t)) {
      const std::size_t indent = line.find_first_not_of(' ');
      if (indent == std::string::npos || line[indent] == '#' || line[indent] == '-') continue;
      const std::size_t colon = line.find(':', indent);
      if (colon == std::string::npos) continue;
      const std::string key = line.substr(indent, colon - indent);
      if (key.find_first_of(" {[\"'") != std::string::npos) continue;
      while (!stack.empty() && stack.back().first >= indent) stack.pop_back();
      std::string path;
      for (const auto& [i, k] : stack) path += k + ".";
      path += key;
      stack.emplace_back(indent, key);
      out.push_back(path);
    }
    return out;
  }

  void mutate(Mutant& m) {
    static const std::vector<std::string> hostile_numbers = {"0",
                                                             "-1",
                                                             "1e308",
                                                             "-1e308",
                                                             "1e-320",
                                                             "5e-324",
                                                             "nan",
                                                             ".nan",
                                                             ".inf",
                                                             "-.inf",
                                                             "1e400",
                                                             "99999999999",
                                                             "1e-12",
                                                             "1e-9",
                                                             "-0",
                                                             "20",
                                                             "1e4000",
                                                             "18446744073709551616",
                                                             "-18446744073709551617",
                                                             "3.5",
                                                             "0x10",
                                                             "1_000",
                                                             "pi",
                                                             "nan*pi",
                                                             "1e308*pi",
                                                             "pi/1e-320",
                                                             "1000001",
                                                             "0.0000001",
                                                             "2147483648",
                                                             "~",
                                                             "[]",
                                                             "{}"};
    static const std::vector<std::string> hostile_polynomials = {"(x1 + y1 + x2 + y2 + x3 + y3 + 1)^8 - 1",
                                                                 "(x + y + 1)^64",
                                                                 "0*((((1e4000)^64)^64)^64)",
                                                                 "x^0000000064 - 1",
                                                                 "x - 1e309",
                                                                 "x - 1e4000",
                                                                 "x^2 + y^2 - 1e-4000",
                                                                 "x/0",
                                                                 "x^-1",
                                                                 "((((((x))))))^2 - 1",
                                                                 "(x1 - x2)^50 - 1",
                                                                 "x1^32*y1^32 - 1",
                                                                 "x^2 + y^2",
                                                                 "1",
                                                                 "",
                                                                 "z",
                                                                 "x y",
                                                                 "x^99",
                                                                 "(x + y)^33 - 1",
                                                                 "x1^2 + y1^2 - 1e308",
                                                                 "x^2 + y^2 - 1/1e-400",
                                                                 "((((((((((((((((((((x))))))))))))))))))))",
                                                                 "x^2 + y^2 - 0.25\xff",
                                                                 "(x^2 + y^2)^16 - 1",
                                                                 "(1e300*x)^2 - 1"};
    static const std::vector<std::string> stray = {"\x00",   "\xff", "\xc3", ":", "[",  "{",  "\t", "\"", "&a", "*a",
                                                   "!!str ", "%",    "- ",   "#", "\n", "? ", "|",  ">",  "'",  ","};
    std::string& t = m.text;
    switch (pick(11)) {
      case 0:
      case 1: {  // a number becomes a hostile value
        const auto nums = numbers(t);
        if (nums.empty()) break;
        const auto [pos, len] = nums[pick(nums.size())];
        const std::string v = hostile_numbers[pick(hostile_numbers.size())];
        t.replace(pos, len, v);
        m.what += "; number -> " + v;
        break;
      }
      case 2: {  // a quoted string (a polynomial, a name) becomes a hostile polynomial
        const auto qs = quoted(t);
        if (qs.empty()) break;
        const auto [pos, len] = qs[pick(qs.size())];
        const std::string v = hostile_polynomials[pick(hostile_polynomials.size())];
        t.replace(pos, len, v);
        m.what += "; string -> " + v;
        break;
      }
      case 3: {  // delete a line
        auto lines = split_lines(t);
        if (lines.empty()) break;
        const std::size_t i = pick(lines.size());
        lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(i));
        t = join_lines(lines);
        m.what += "; delete line " + std::to_string(i + 1);
        break;
      }
      case 4: {  // double a line
        auto lines = split_lines(t);
        if (lines.empty()) break;
        const std::size_t i = pick(lines.size());
        lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(i), lines[i]);
        t = join_lines(lines);
        m.what += "; double line " + std::to_string(i + 1);
        break;
      }
      case 5: {  // swap two neighbouring lines
        auto lines = split_lines(t);
        if (lines.size() < 2) break;
        const std::size_t i = pick(lines.size() - 1);
        std::swap(lines[i], lines[i + 1]);
        t = join_lines(lines);
        m.what += "; swap lines " + std::to_string(i + 1);
        break;
      }
      case 6: {  // a stray byte or token
        const std::string v = stray[pick(stray.size())];
        const std::size_t pos = pick(t.size() + 1);
        t.insert(pos, v.empty() ? std::string(1, '\0') : v);
        m.what += "; insert byte at " + std::to_string(pos);
        break;
      }
      case 7: {  // truncate
        const std::size_t pos = pick(t.size() + 1);
        t.resize(pos);
        m.what += "; truncate at " + std::to_string(pos);
        break;
      }
      case 8: {  // re-indent a line
        auto lines = split_lines(t);
        if (lines.empty()) break;
        const std::size_t i = pick(lines.size());
        lines[i] = (pick(2) ? std::string("  ") : std::string()) +
                   lines[i].substr(std::min<std::size_t>(lines[i].size(), pick(3)));
        t = join_lines(lines);
        m.what += "; indent line " + std::to_string(i + 1);
        break;
      }
      case 9: {  // robots pile up: many copies of a robot line (scaling)
        auto lines = split_lines(t);
        for (std::size_t i = 0; i < lines.size(); ++i) {
          if (lines[i].find("x_m:") == std::string::npos || lines[i].find("- ") == std::string::npos) continue;
          const std::size_t copies = 1 + pick(40);
          lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(i), copies, lines[i]);
          m.what += "; robot line " + std::to_string(i + 1) + " x" + std::to_string(copies + 1);
          break;
        }
        t = join_lines(lines);
        break;
      }
      default: {  // an override of a key of the file
        const auto ks = keys(t);
        if (ks.empty()) break;
        const std::string key = ks[pick(ks.size())];
        const std::string v = pick(2) ? hostile_numbers[pick(hostile_numbers.size())]
                                      : "\"" + hostile_polynomials[pick(hostile_polynomials.size())] + "\"";
        m.overrides.push_back(worlds::ScenarioOverride{key, v});
        m.what += "; --set " + key + "=" + v;
        break;
      }
    }
  }

  std::vector<std::pair<std::string, std::string>> bases_;
  std::mt19937_64 rng_;
};

/// What validating a mutant gave.
struct Verdict {
  bool valid{false};
  double seconds{0.0};
  std::vector<std::string> unlocated;  ///< error lines without file:line:col or a --set
  std::string first_error;
};

/// Whether an error line names its place: "FILE:LINE:COL: error: ..." or "--set 'k=v': error: ...".
inline bool is_located(const worlds::ScenarioDiagnostic& d) {
  return d.location.line > 0 || d.location.file.starts_with("--set");
}

/// Validates a mutant as `hybridnav validate` does: load, build the controller, check the physics world.
inline Verdict validate_mutant(const Mutant& m, const std::string& file_name = "mutant.yaml") {
  Verdict v;
  const auto start = std::chrono::steady_clock::now();
  try {
    const worlds::Scenario s = worlds::load_scenario_text(m.text, file_name, m.overrides);
    const engine::ControllerSetup setup = engine::build_controller(s);
    robots::validate_config(engine::physics_config(s));
    v.valid = true;
  } catch (const worlds::ScenarioError& e) {
    for (const auto& d : e.diagnostics()) {
      if (!is_located(d)) v.unlocated.push_back(d.format());
    }
    v.first_error = e.diagnostics().empty() ? std::string() : e.diagnostics().front().format();
  } catch (const std::exception& e) {
    v.unlocated.push_back(std::string("exception outside the loader: ") + e.what());
    v.first_error = e.what();
  }
  v.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return v;
}

}  // namespace hybridnav::fuzz
