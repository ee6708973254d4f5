// The schema as one field table: docs/scenarios.md's key tables are the tables' markdown, every
// scenario file round-trips through scenario.yaml, and mutated files end in located errors.

#include "test_files.hpp"
#include "worlds/scenario_fields.hpp"
#include "worlds/scenario_loader.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

using namespace hybridnav;
using namespace hybridnav::worlds;
namespace fs = std::filesystem;

namespace {

std::string source_dir() { return HYBRIDNAV_SOURCE_DIR; }

using hybridnav::test::doc_table;
using hybridnav::test::read_text;

std::vector<fs::path> scenario_files() {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(source_dir() + "/scenarios")) {
    if (e.is_regular_file() && e.path().extension() == ".yaml") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

TEST_CASE("docs/scenarios.md's key tables are the loader's field tables", "[scenario][schema]") {
  const std::string doc = read_text(source_dir() + "/docs/scenarios.md");
  REQUIRE(!doc.empty());
  const auto sections = schema_markdown();
  CHECK(sections.size() >= 20);
  for (const auto& section : sections) {
    CAPTURE(section.heading);
    // On a mismatch the expected table is printed: paste it into the doc (or fix the field table).
    CHECK(doc_table(doc, std::string(section.heading)) == section.markdown);
  }
}

TEST_CASE("a field's range refuses what it documents, with the key's place", "[scenario][schema]") {
  const std::string text =
      "version: 1\n"
      "robots:\n"
      "  - {x_m: 0, y_m: 0, theta_rad: 0}\n"
      "patrol:\n"
      "  - {robots: [1], polynomials: [\"x^2 + y^2 - 1\"]}\n"
      "ground:\n"
      "  wheel_friction: 20\n"
      "noise: {axle_length_sigma: 0.2, delay_ticks: 2000}\n";
  std::vector<ScenarioDiagnostic> diags;
  try {
    load_scenario_text(text, "r.yaml");
  } catch (const ScenarioError& e) {
    diags = e.diagnostics();
  }
  REQUIRE(diags.size() == 3);
  // In the order of the sections and of their tables, each at its value.
  CHECK(diags[0].format() == "r.yaml:8:46: error: noise.delay_ticks: must be between 0 and 1000, got 2000");
  CHECK(diags[1].format() ==
        "r.yaml:8:28: error: noise.axle_length_sigma: must be at most 0.1 (a fraction of the nominal value), got 0.2");
  CHECK(diags[2].format() ==
        "r.yaml:7:19: error: ground.wheel_friction: must be at most 10 (Bullet's friction cap), got 20.0");
  // The same ranges are the docs' range column.
  const auto& ground = ground_fields();
  const auto friction =
      std::find_if(ground.begin(), ground.end(), [](const auto& f) { return f.key == "wheel_friction"; });
  REQUIRE(friction != ground.end());
  CHECK(friction->range.text() == "[0, 10]");
  CHECK(friction->range.contains(10.0));
  CHECK(!friction->range.contains(10.000001));
}

TEST_CASE("every scenario file loads, emits and loads back to the same scenario", "[scenario][schema]") {
  const auto files = scenario_files();
  CHECK(files.size() >= 20);
  for (const auto& f : files) {
    CAPTURE(f.string());
    const Scenario a = load_scenario_file(f.string());
    const std::string emitted = emit_scenario(a);
    const Scenario b = load_scenario_text(emitted, "scenario.yaml");
    // Written again, the reloaded scenario is the same text: every field the tables know survives.
    CHECK(emit_scenario(b) == emitted);
    // And what the tables do not write as fields: the polynomials, exactly.
    REQUIRE(b.robots.size() == a.robots.size());
    REQUIRE(b.patrol.size() == a.patrol.size());
    for (std::size_t i = 0; i < a.patrol.size(); ++i) {
      CHECK(b.patrol[i].robots == a.patrol[i].robots);
      REQUIRE(b.patrol[i].polynomials.size() == a.patrol[i].polynomials.size());
      for (std::size_t k = 0; k < a.patrol[i].polynomials.size(); ++k) {
        CHECK(b.patrol[i].polynomials[k].polynomial == a.patrol[i].polynomials[k].polynomial);
      }
    }
    REQUIRE(b.formation.size() == a.formation.size());
    for (std::size_t k = 0; k < a.formation.size(); ++k) CHECK(b.formation[k].polynomial == a.formation[k].polynomial);
    REQUIRE(b.obstacles.size() == a.obstacles.size());
    for (std::size_t k = 0; k < a.obstacles.size(); ++k) {
      CHECK(b.obstacles[k].boundary.polynomial == a.obstacles[k].boundary.polynomial);
    }
    CHECK(b.controller.explicit_design.has_value() == a.controller.explicit_design.has_value());
    if (a.controller.explicit_design) {
      CHECK(b.controller.explicit_design->g.size() == a.controller.explicit_design->g.size());
      CHECK(b.controller.explicit_design->lambda.size() == a.controller.explicit_design->lambda.size());
    }
  }
}

TEST_CASE("mutated files are refused at a place inside the file and a key, or round-trip", "[scenario][fuzz]") {
  std::mt19937_64 rng(2024);
  const char* files[] = {"example1.yaml", "example2.yaml", "example3.yaml", "experiment2.yaml"};
  const char* words[] = {"robots", "x_m", "mu", "gamma1", "chi", "polynomials", "boundary", "timing"};
  // Errors about the whole file have no key path.
  const auto whole_file = [](const std::string& m) {
    return m.starts_with("YAML syntax") || m.starts_with("invalid UTF-8") || m.starts_with("the file is empty") ||
           m.starts_with("missing required key") || m.starts_with("expected a map of keys") ||
           m.starts_with("keys must be plain names") || m.starts_with("the scenario gives neither") ||
           m.starts_with("too many errors");
  };
  std::size_t loaded = 0;
  std::size_t rejected = 0;
  for (const char* f : files) {
    const std::string original = read_text(source_dir() + "/scenarios/paper/" + f);
    for (int trial = 0; trial < 150; ++trial) {
      std::string text = original;
      const int kind = trial % 5;
      std::uniform_int_distribution<std::size_t> pos(0, text.size() - 1);
      if (kind == 0) {  // flip bytes
        for (int k = 0; k < 3; ++k) text[pos(rng)] = static_cast<char>(rng() & 0xFF);
      } else if (kind == 1) {  // cut a line
        std::size_t a = text.rfind('\n', pos(rng));
        a = a == std::string::npos ? 0 : a;
        const std::size_t b = text.find('\n', a + 1);
        text.erase(a, b == std::string::npos ? std::string::npos : b - a);
      } else if (kind == 2) {  // rename a key
        const std::string w = words[rng() % 8];
        const std::size_t at = text.find(w + ":", pos(rng) / 2);
        if (at != std::string::npos) text.replace(at, w.size(), w + "z");
      } else if (kind == 3) {  // cut the text short
        text.resize(pos(rng));
      } else {  // duplicate a line
        std::size_t a = text.rfind('\n', pos(rng));
        a = a == std::string::npos ? 0 : a + 1;
        const std::size_t b = text.find('\n', a);
        const std::string line = text.substr(a, b == std::string::npos ? std::string::npos : b - a + 1);
        text.insert(a, line);
      }
      const int lines = static_cast<int>(std::count(text.begin(), text.end(), '\n')) + 1;
      CAPTURE(f, trial, text);
      try {
        const Scenario s = load_scenario_text(text, f);
        ++loaded;
        // Accepted: scenario.yaml of it loads back to the same scenario.
        const std::string emitted = emit_scenario(s);
        CHECK(emit_scenario(load_scenario_text(emitted, "scenario.yaml")) == emitted);
      } catch (const ScenarioError& e) {
        ++rejected;
        REQUIRE(!e.diagnostics().empty());
        for (const auto& d : e.diagnostics()) {
          CAPTURE(d.format());
          CHECK(d.location.file == f);
          CHECK(d.location.line >= 1);
          CHECK(d.location.line <= lines);
          CHECK(d.location.column >= 1);
          CHECK((!d.key_path.empty() || whole_file(d.message)));
          CHECK(!d.message.empty());
        }
      }
      // Any other exception type, a crash or a hang fails the test.
    }
  }
  // Both outcomes occur (the mutations are not all fatal, nor all harmless).
  CHECK(rejected > 100);
  CHECK(loaded > 20);
}

namespace {
std::vector<ScenarioDiagnostic> errors_in(const std::string& text, const std::vector<ScenarioOverride>& sets = {}) {
  try {
    load_scenario_text(text, "t.yaml", sets);
  } catch (const ScenarioError& e) {
    return e.diagnostics();
  }
  return {};
}
}  // namespace

TEST_CASE("a bad polynomial is one error, not also the sizes that follow from it", "[scenario][schema]") {
  std::string text = read_text(source_dir() + "/scenarios/paper/example2.yaml");
  const std::string good = "\"x^4 - x^2 + y^2 - 1/100\"";
  REQUIRE(text.find(good) != std::string::npos);
  text.replace(text.find(good), good.size(), "\"x^4 - x^2 + y^2 - 1/100)\"");
  const auto diags = errors_in(text);
  REQUIRE(diags.size() == 1);  // before: also "controller.explicit.Lambda: expected a 0 x 0 matrix"
  CHECK(diags[0].key_path == "patrol[1].polynomials[1]");
  CHECK(diags[0].message == "unexpected ')'");
  // A Lambda of the wrong size is still refused when the targets are fine.
  std::string wrong = read_text(source_dir() + "/scenarios/paper/example2.yaml");
  const std::string row = "      - [\"0\", \"0\", \"x3^2*(1 - 2*x3^2)^2 + y3^2\"]\n";
  REQUIRE(wrong.find(row) != std::string::npos);
  wrong.erase(wrong.find(row), row.size());
  const auto size_error = errors_in(wrong);
  REQUIRE(size_error.size() == 1);
  CHECK(size_error[0].message.starts_with("expected a 3 x 3 matrix"));
}

TEST_CASE("controller.explicit needs g, and f_b and Lambda together or not at all", "[scenario][schema]") {
  const std::string head =
      "version: 1\n"
      "robots:\n"
      "  - {x_m: 0.5, y_m: 0.2, theta_rad: 0}\n"
      "patrol:\n"
      "  - {robots: [1], polynomials: [\"x^2 + y^2 - 1\"]}\n"
      "controller:\n";
  const Scenario g_only = load_scenario_text(head + "  explicit: {g: [[\"y1\"], [\"-x1\"]]}\n", "t.yaml");
  REQUIRE(g_only.controller.explicit_design);
  CHECK(g_only.controller.explicit_design->f_b.empty());
  CHECK(g_only.controller.explicit_design->lambda.empty());
  const auto half = errors_in(head + "  explicit: {g: [[\"y1\"], [\"-x1\"]], f_b: [\"0\", \"0\"]}\n");
  REQUIRE(half.size() == 1);
  CHECK(half[0].key_path == "controller.explicit.f_b");
  CHECK(half[0].message.starts_with("give f_b and Lambda together, or neither"));
  const auto no_g = errors_in(head + "  explicit: {f_b: [\"0\", \"0\"], Lambda: [[\"1\"]]}\n");
  REQUIRE(!no_g.empty());
  CHECK(no_g[0].message == "missing required key 'g'");
}

TEST_CASE("placement errors number robots from 1 and say which point is where", "[scenario][schema]") {
  const std::string text =
      "version: 1\n"
      "robots:\n"
      "  - {x_m: 0, y_m: 0, theta_rad: 0}\n"
      "  - {name: b, x_m: 0.5, y_m: 0.6, theta_rad: 0}\n"
      "patrol:\n"
      "  - {robots: all, polynomials: [\"x^2 + y^2 - 1\"]}\n";
  const auto diags = errors_in(text, {parse_override("arena.y_max_m=0.62")});
  REQUIRE(diags.size() == 1);
  CHECK(diags[0].key_path == "robots[2].y_m");
  CHECK(diags[0].format() ==
        "t.yaml:4:30: error: robots[2].y_m: robot 2 ('b'): its chassis (radius 0.055 m) around the wheel axle at "
        "(0.4, 0.6) (P at (0.5, 0.6) minus the look-ahead 0.1 m along the heading) is not inside the arena "
        "[-1.6, 1.6] x [-1.0, 0.62]");
}
