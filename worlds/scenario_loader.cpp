#include "worlds/scenario_loader.hpp"

#include "common/text_file.hpp"
#include "worlds/scenario_fields.hpp"
#include "worlds/scenario_sections.hpp"
#include "worlds/strict_yaml_reader.hpp"

#include <yaml-cpp/yaml.h>

namespace hybridnav::worlds {

SourceLocation location_of(const Scenario& s, const std::string& key_path) {
  const auto it = s.locations.find(key_path);
  if (it != s.locations.end()) return it->second;
  return SourceLocation{s.source_file, 0, 0};
}

std::size_t target_polynomial_count(const Scenario& scenario) {
  std::size_t s = scenario.formation.size();
  for (const auto& p : scenario.patrol) s += p.robots.size() * p.polynomials.size();
  return s;
}

std::string kinematic_mode_warning(const Scenario& s) {
  std::vector<std::string> keys;
  const SourceLocation* first = nullptr;
  const auto consider = [&](const std::string& key, const SourceLocation& at) {
    keys.push_back(key);
    const bool earlier = first == nullptr || (at.file == s.source_file && first->file != s.source_file) ||
                         (at.file == first->file && at.line < first->line);
    if (earlier) first = &at;
  };
  for (const auto& [key, at] : s.locations) {
    for (const char* section : {"noise.", "estimation.", "ground."}) {
      // The keys of the section itself (ground.patches, not each patch's keys).
      if (key.starts_with(section) && key.find_first_of(".[", std::string_view(section).size()) == std::string::npos) {
        consider(key, at);
      }
    }
  }
  if (!s.disturbances.empty()) consider("disturbances", location_of(s, "disturbances"));
  if (keys.empty()) return "";
  std::string list;
  for (const auto& k : keys) list += (list.empty() ? "" : ", ") + k;
  SourceLocation at = *first;
  if (at.line == 0 && at.file == s.source_file) at = SourceLocation{s.source_file, 1, 1};
  return format_warning(at, "",
                        list +
                            ": ignored in kinematic mode (noise, estimation, ground friction and pushes "
                            "act on the physics world only)");
}

Scenario load_scenario_text(std::string_view yaml_text, const std::string& file_name,
                            const std::vector<ScenarioOverride>& overrides) {
  Scenario s;
  s.source_file = file_name;
  std::vector<ScenarioDiagnostic> diags;
  if (yaml_text.size() > kMaxScenarioFileBytes) {  // files are refused at this size before reading
    throw single_error(file_name, 0, 0, "",
                       "the text is larger than " + std::to_string(kMaxScenarioFileBytes >> 20) +
                           " MiB; a scenario is at most that long");
  }
  // Text is UTF-8: an invalid byte would end up in names and messages that no JSON reader accepts.
  if (const std::size_t bad = first_invalid_utf8(yaml_text); bad != std::string_view::npos) {
    int line = 1;
    int column = 1;
    for (std::size_t i = 0; i < bad; ++i) {
      if (yaml_text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    throw single_error(file_name, line, column, "",
                       "invalid UTF-8 (byte 0x" + hex_byte(static_cast<unsigned char>(yaml_text[bad])) +
                           "): scenario files are UTF-8 text");
  }
  for (const auto& o : overrides) {
    const std::string both = o.key_path + "=" + o.value;
    if (const std::size_t bad = first_invalid_utf8(both); bad != std::string_view::npos) {
      throw single_error(
          "--set", 0, 0, "",
          "invalid UTF-8 (byte 0x" + hex_byte(static_cast<unsigned char>(both[bad])) + ") in an override");
    }
  }
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::ParserException& e) {
    throw single_error(file_name, e.mark.is_null() ? 0 : e.mark.line + 1, e.mark.is_null() ? 0 : e.mark.column + 1, "",
                       "YAML syntax: " + e.msg);
  } catch (const std::exception& e) {
    throw single_error(file_name, 1, 1, "", std::string("cannot read YAML: ") + e.what());
  }
  for (const auto& o : overrides) {
    try {
      apply_override(root, o);
    } catch (const std::exception& e) {
      throw single_error(override_file(o), 0, 0, o.key_path, e.what());
    }
  }
  StrictYamlReader r(file_name, yaml_text, diags, s.locations, overrides);
  try {
    if (!root.IsDefined() || root.IsNull()) {
      r.error(SourceLocation{file_name, 1, 1}, "",
              "the file is empty: expected a scenario (a map with 'version' and 'robots')");
      throw ScenarioError(diags);
    }
    if (!r.check_map(root, "", field_keys(top_level_fields()))) throw ScenarioError(diags);
    for (const auto& f : top_level_fields()) {
      if (f.required) r.require(root, "", f.key);
    }
    long long version = 1;
    if (r.integer(root, "", "version", version, 0, 1000000) && version != 1) {
      r.error(StrictYamlReader::get(root, "version"), "version",
              "unsupported schema version " + std::to_string(version) + " (this hybridnav reads version 1)");
    }
    read_scenario_sections(r, root, s);
    if (!s.robots.empty() && s.patrol.empty() && s.formation.empty() && diags.empty() &&
        s.controller.type != controller::ControllerType::External) {
      r.error(root, "",
              "the scenario gives neither 'patrol' nor 'formation' polynomials: there is no target set "
              "(controller.type: external drives the robots from Python without one)");
    }
    if (s.noise.sensing.delay_ticks > 0 &&
        s.noise.sensing.delay_ticks * s.timing.control_period_s > s.timing.duration_s) {
      r.error(r.location("noise.delay_ticks"), "noise.delay_ticks", "the delay is longer than the run");
    }
    if (s.estimation.wheel_calibration == EstimationSettings::WheelCalibration::Online &&
        s.estimation.calibration_window_s < s.timing.control_period_s) {
      r.error(r.location("estimation.calibration_window_s"), "estimation.calibration_window_s",
              "the calibration window is shorter than one control period (timing.control_period_s)");
    }
    check_step_counts(r, s);
    check_controller_combinations(r, s);
    if (!r.has_errors()) check_physical_setup(r, s);
  } catch (const ScenarioError&) {
    throw;
  } catch (const std::exception& e) {
    r.error(SourceLocation{file_name, 0, 0}, "", std::string("internal error while reading: ") + e.what());
  }
  if (!diags.empty()) throw ScenarioError(std::move(diags));
  return s;
}

Scenario load_scenario_file(const std::string& path, const std::vector<ScenarioOverride>& overrides) {
  std::string text;
  try {
    text = common::read_text_file(path, kMaxScenarioFileBytes);
  } catch (const common::TextFileError& e) {
    using Kind = common::TextFileError::Kind;
    switch (e.kind()) {
      case Kind::Folder:
        throw single_error(path, 0, 0, "", "is a folder, not a scenario file");
      case Kind::TooLong:
        throw single_error(path, 0, 0, "",
                           "the file is larger than " + std::to_string(kMaxScenarioFileBytes >> 20) +
                               " MiB; a scenario file is at most that long");
      case Kind::Missing:
        throw single_error(path, 0, 0, "", "cannot open the file");
      case Kind::Unreadable:
        throw single_error(path, 0, 0, "", e.reason());
    }
    throw;
  }
  return load_scenario_text(text, path, overrides);
}

}  // namespace hybridnav::worlds
