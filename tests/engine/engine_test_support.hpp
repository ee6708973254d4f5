#pragma once
// Helpers for the engine tests: run a paper scenario with overrides into a fresh folder, read
// the CSV it wrote.

#include "engine/controller_setup.hpp"
#include "engine/run.hpp"
#include "test_files.hpp"
#include "worlds/scenario_loader.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace hybridnav::test {

inline std::string paper_scenario(const std::string& name) {
  return std::string(HYBRIDNAV_SOURCE_DIR) + "/scenarios/paper/" + name;
}

/// A fresh, empty folder under the system temp directory (named by the process: test programs
/// running at once do not share it).
inline std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("hybridnav-test-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

inline worlds::Scenario load(const std::string& file, const std::vector<std::string>& sets = {}) {
  std::vector<worlds::ScenarioOverride> overrides;
  for (const auto& s : sets) overrides.push_back(worlds::parse_override(s));
  return worlds::load_scenario_file(paper_scenario(file), overrides);
}

inline engine::RunResult run(const worlds::Scenario& s, engine::RunMode mode, const std::filesystem::path& out) {
  const engine::ControllerSetup setup = engine::build_controller(s);
  engine::RunSettings settings;
  settings.out_dir = out;
  settings.scenario_path = s.source_file;
  return engine::run_scenario(s, setup, mode, settings);
}

/// A CSV file as header names and rows of fields.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    throw std::runtime_error("no column " + name);
  }
};

inline Csv read_csv(const std::filesystem::path& p) {
  Csv csv;
  std::istringstream in(read_text(p));
  std::string line;
  auto split = [](const std::string& l) {
    std::vector<std::string> out;
    std::string field;
    bool quoted = false;
    for (char c : l) {
      if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        out.push_back(field);
        field.clear();
      } else {
        field.push_back(c);
      }
    }
    out.push_back(field);
    return out;
  };
  if (std::getline(in, line)) csv.header = split(line);
  while (std::getline(in, line)) csv.rows.push_back(split(line));
  return csv;
}

/// Pose of P of every robot at the last sample: robot (1-based) -> (x, y).
inline std::map<int, std::pair<double, double>> final_positions(const Csv& t) {
  std::map<int, std::pair<double, double>> out;
  const std::size_t cr = t.column("robot"), cx = t.column("x_m"), cy = t.column("y_m");
  for (const auto& r : t.rows) out[std::stoi(r[cr])] = {std::stod(r[cx]), std::stod(r[cy])};
  return out;
}

}  // namespace hybridnav::test
