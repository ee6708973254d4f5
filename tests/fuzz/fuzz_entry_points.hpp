#pragma once
// The four fuzzed entry points (issue 27, docs/robustness-of-input.md "Coverage-guided fuzzing"):
// one input in, the house contract checked: no crash, no hang, no non-finite number accepted, every
// error located. Shared by the libFuzzer targets (tests/fuzz/fuzz_*.cpp, built with clang by
// tests/fuzz/clang/) and the corpus replay test (test_fuzz_corpus.cpp, the normal build), so that
// every committed seed and crasher runs in CI without clang too.
//
// Inputs:
// - scenario:   a scenario's YAML text; after a line "#--set" (a YAML comment), each further line
//               is one `--set KEY=VALUE` override.
// - polynomial: the first byte picks the variables, k = (byte + 2) % 5 (so '0'..'4' give 0..4): 0 is
//               x, y; k > 0 is x1, y1, ..., xk, yk. The rest is the expression.
// - run_folder: a run folder's files, each after a line "==> NAME <==" (the format of `head` on
//               several files): scenario.yaml, trajectory.csv, timeseries.csv, events.csv, summary.json.
// - plan:       a campaign folder the same way: plan.json, scenario.yaml, runs/NNNNNN/run.json and
//               runs/NNNNNN/summary.json.
//
// A broken contract throws ContractViolation (not a std::exception, so no reader's catch takes it).

#include "controller/polynomial_parser.hpp"
#include "engine/campaigns/campaign_merge.hpp"
#include "engine/campaigns/campaign_plan.hpp"
#include "engine/run_folder_contents.hpp"
#include "engine/run_summary.hpp"
#include "pictures/run_pictures.hpp"
#include "pictures/run_plots.hpp"
#include "worlds/scenario_loader.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hybridnav::fuzz {

/// What the fuzzer found: the contract the input broke.
struct ContractViolation {
  std::string what;
};

[[noreturn]] inline void violation(const std::string& what) { throw ContractViolation{what}; }

inline void require(bool ok, const std::string& what) {
  if (!ok) violation(what);
}

/// Whether a CSV text has an unquoted cell that is a non-finite number as C++ prints it ("nan",
/// "-inf", ...).
inline bool has_non_finite_cell(std::string_view csv) {
  std::size_t at = 0;
  while (at <= csv.size()) {
    if (at < csv.size() && csv[at] == '"') {  // a quoted cell: text, skipped ("" is a quote)
      for (++at; at < csv.size(); ++at) {
        if (csv[at] == '"' && (at + 1 >= csv.size() || csv[at + 1] != '"')) break;
        if (csv[at] == '"') ++at;
      }
      at = csv.find_first_of(",\n", at);
      if (at == std::string_view::npos) return false;
      ++at;
      continue;
    }
    std::size_t end = csv.find_first_of(",\n", at);
    if (end == std::string_view::npos) end = csv.size();
    std::string cell(csv.substr(at, end - at));
    std::transform(cell.begin(), cell.end(), cell.begin(), [](unsigned char c) { return std::tolower(c); });
    if (!cell.empty() && (cell[0] == '-' || cell[0] == '+')) cell.erase(0, 1);
    if (cell == "nan" || cell == "inf" || cell == "infinity") return true;
    at = end + 1;
  }
  return false;
}

// ---------------------------------------------------------------- scenario loader with --set

/// Splits a scenario input into the YAML text and its override lines.
inline std::pair<std::string, std::vector<std::string>> split_scenario_input(std::string_view data) {
  static constexpr std::string_view marker = "\n#--set\n";
  const std::size_t at = data.find(marker);
  if (at == std::string_view::npos) return {std::string(data), {}};
  std::vector<std::string> sets;
  std::string_view rest = data.substr(at + marker.size());
  while (!rest.empty()) {
    const std::size_t nl = rest.find('\n');
    sets.emplace_back(rest.substr(0, nl));
    rest = nl == std::string_view::npos ? std::string_view{} : rest.substr(nl + 1);
  }
  return {std::string(data.substr(0, at + 1)), sets};
}

/// Whether a diagnostic names its place: "FILE:LINE:COL" or the override ("--set 'k=v'").
inline bool is_located(const worlds::ScenarioDiagnostic& d) {
  return d.location.line > 0 || d.location.file.starts_with("--set");
}

/// Loads the scenario as `hybridnav validate --set ...` does. A loaded scenario is written back as
/// scenario.yaml is (no non-finite number in it) and must load again to the same text; every
/// refusal is located.
inline void check_scenario_input(std::string_view data) {
  const auto [text, set_lines] = split_scenario_input(data);
  std::vector<worlds::ScenarioOverride> overrides;
  for (std::string line : set_lines) {
    line = line.substr(0, line.find('\0'));  // what a command line can pass

    try {
      overrides.push_back(worlds::parse_override(line));
    } catch (const std::invalid_argument& e) {
      // The CLI prints this and exits 2: it must quote the override.
      require(std::string(e.what()).find(line) != std::string::npos,
              "a refused --set does not quote the override: " + std::string(e.what()));
      return;
    }
  }
  worlds::Scenario s;
  try {
    s = worlds::load_scenario_text(text, "fuzz.yaml", overrides);
  } catch (const worlds::ScenarioError& e) {
    require(!e.diagnostics().empty(), "a ScenarioError without a diagnostic");
    for (const auto& d : e.diagnostics()) require(is_located(d), "unlocated error: " + d.format());
    return;
  } catch (const std::exception& e) {
    violation(std::string("exception outside the loader's errors: ") + e.what());
  }
  // A non-finite number would be written as .nan or .inf, which the loader refuses: the round trip
  // catches it.
  const std::string emitted = worlds::emit_scenario(s);
  try {
    const worlds::Scenario again = worlds::load_scenario_text(emitted, "scenario.yaml");
    require(worlds::emit_scenario(again) == emitted, "scenario.yaml does not read back to itself");
  } catch (const worlds::ScenarioError& e) {
    violation(std::string("the scenario.yaml written for a loaded scenario does not load: ") + e.what() + "\n" +
              emitted);
  }
}

// ---------------------------------------------------------------- polynomial parser

/// Parses the expression. A refusal has a column inside the expression (or just after it); a
/// polynomial prints as text that parses back to it.
inline void check_polynomial_input(std::string_view data) {
  if (data.empty()) return;
  const unsigned k = (static_cast<unsigned char>(data[0]) + 2u) % 5u;
  const controller::VariableSet vars = k == 0 ? controller::VariableSet::planar() : controller::VariableSet::agents(k);
  const std::string_view text = data.substr(1);
  controller::Polynomial p;
  try {
    p = controller::parse_polynomial(text, vars);
  } catch (const controller::PolynomialParseError& e) {
    require(e.column() >= 1 && e.column() <= text.size() + 1,
            "error column " + std::to_string(e.column()) + " outside 1.." + std::to_string(text.size() + 1));
    require(!e.reason().empty(), "an error without a reason");
    (void)e.caret_lines();
    return;
  } catch (const std::exception& e) {
    violation(std::string("exception outside PolynomialParseError: ") + e.what());
  }
  require(controller::coefficient_bits(p) <= controller::PolynomialParseLimits{}.max_coefficient_bits,
          "a coefficient over the bit limit was accepted");
  const std::string printed = p.to_string(vars);
  controller::PolynomialParseLimits wide;
  wide.max_exponent = 1u << 20;
  wide.max_length = std::size_t(1) << 30;
  wide.max_term_products = std::size_t(1) << 40;
  wide.max_coefficient_bits = std::size_t(1) << 20;
  try {
    require(controller::parse_polynomial(printed, vars, wide) == p, "'" + printed + "' does not parse back to itself");
  } catch (const controller::PolynomialParseError& e) {
    violation("the printed polynomial '" + printed + "' does not parse: " + e.what());
  }
}

// ---------------------------------------------------------------- folders of files

/// The files of an input: "==> NAME <==" lines, each followed by the file's bytes.
inline std::vector<std::pair<std::string, std::string>> split_files(std::string_view data) {
  std::vector<std::pair<std::string, std::string>> files;
  std::size_t pos = 0;
  std::string* current = nullptr;
  while (pos <= data.size()) {
    const std::size_t nl = data.find('\n', pos);
    const std::size_t end = nl == std::string_view::npos ? data.size() : nl + 1;
    const std::string_view line = data.substr(pos, end - pos);
    std::string_view bare = line;
    if (!bare.empty() && bare.back() == '\n') bare.remove_suffix(1);
    if (bare.starts_with("==> ") && bare.ends_with(" <==") && bare.size() >= 8) {
      files.emplace_back(std::string(bare.substr(4, bare.size() - 8)), std::string());
      current = &files.back().second;
    } else if (current != nullptr) {
      current->append(line);
    }
    if (nl == std::string_view::npos) break;
    pos = nl + 1;
  }
  return files;
}

/// A scratch folder of this process (in /dev/shm when there is one), emptied; removed at exit.
struct ScratchFolder {
  std::filesystem::path dir;
  explicit ScratchFolder(const std::string& name) {
    namespace fs = std::filesystem;
    const fs::path base = fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    dir = base / ("hybridnav-fuzz-" + name + "-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~ScratchFolder() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
};

/// Makes dir afresh and writes into it the input's files whose names are in allowed (a pattern).
inline void write_files(const std::filesystem::path& dir, const std::vector<std::pair<std::string, std::string>>& files,
                        const std::regex& allowed) {
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const auto& [name, bytes] : files) {
    if (!std::regex_match(name, allowed)) continue;
    const std::filesystem::path path = dir / name;
    std::filesystem::create_directories(path.parent_path());
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
}

/// Whether an error message names a file or folder under dir (the place of the error).
inline bool names_place(const std::string& message, const std::filesystem::path& dir) {
  return message.find(dir.string()) != std::string::npos;
}

inline bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

// ---------------------------------------------------------------- run folder

/// Reads a run folder as `render` (the run log, --plots' series and plot data) and `merge`
/// (summary.json) do.
inline void check_run_folder_input(std::string_view data, const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  static const std::regex names("scenario\\.yaml|trajectory\\.csv|timeseries\\.csv|events\\.csv|summary\\.json");
  write_files(dir, split_files(data), names);

  // render: the run log.
  try {
    const engine::RunFolderContents log = engine::read_run_folder(dir);
    require(!log.times_s.empty(), "a run log without samples");
    require(all_finite(log.times_s), "a non-finite sample time was accepted");
    require(
        std::adjacent_find(log.times_s.begin(), log.times_s.end(), std::greater_equal<double>()) == log.times_s.end(),
        "sample times are not strictly increasing");
    require(log.samples.size() == log.times_s.size() * log.robot_count, "samples do not fill times x robots");
    for (const auto& s : log.samples) {
      require(std::isfinite(s.x_m) && std::isfinite(s.y_m) && std::isfinite(s.theta_rad) && std::isfinite(s.axle_x_m) &&
                  std::isfinite(s.axle_y_m),
              "a non-finite pose was accepted");
    }
    const double mid = log.start_s() + 0.5 * (log.end_s() - log.start_s());
    for (std::size_t i = 0; i < log.robot_count; ++i) {
      const engine::RobotSample s = log.pose_at(i, log.checked_time(mid));
      require(std::isfinite(s.x_m) && std::isfinite(s.y_m) && std::isfinite(s.theta_rad) && std::isfinite(s.axle_x_m),
              "an interpolated pose is not finite");
    }
  } catch (const engine::RunFolderError& e) {
    require(names_place(e.what(), dir), std::string("a run log error that names no file: ") + e.what());
  } catch (const std::exception& e) {
    violation(std::string("read_run_folder: exception outside RunFolderError: ") + e.what());
  }

  // render --plots: timeseries.csv, trajectory.csv and events.csv as series.
  try {
    const auto series = pictures::read_run_series({dir});
    (void)pictures::run_plots(series);  // the plots' data (drawing them needs OSMesa)
    for (const auto& run : series) {
      require(all_finite(run.jump_times_s), "a non-finite jump time in events.csv was accepted");
      for (const auto* table : {&run.series, &run.trajectory}) {
        for (const auto& column : table->values) {
          require(column.size() == table->rows(), "a table's columns differ in length");
        }
      }
    }
  } catch (const engine::RunFolderError& e) {
    require(names_place(e.what(), dir), std::string("a run log error that names no file: ") + e.what());
  } catch (const pictures::PictureInputError& e) {
    require(names_place(e.what(), dir), std::string("a picture input error that names no file: ") + e.what());
  } catch (const std::exception& e) {
    violation(std::string("read_run_series: exception outside RunFolderError and PictureInputError: ") + e.what());
  }

  // merge: summary.json, strict; what it reads writes back to itself.
  if (fs::exists(dir / "summary.json")) {
    try {
      const engine::RunSummary s = engine::read_run_summary(dir / "summary.json");
      const std::string text = engine::summary_text(s);
      // A non-finite number would be written as null, which from_json refuses.
      const engine::RunSummary again = engine::from_json(nlohmann::json::parse(text), "again");
      require(again == s, "summary.json does not read back to the same summary:\n" + text);
    } catch (const ContractViolation&) {
      throw;
    } catch (const std::runtime_error& e) {
      require(names_place(e.what(), dir), std::string("a summary error that names no file: ") + e.what());
    } catch (const std::exception& e) {
      violation(std::string("read_run_summary: exception outside std::runtime_error: ") + e.what());
    }
  }
}

// ---------------------------------------------------------------- campaign plan

/// Reads a campaign folder as `merge` does (plan.json, scenario.yaml, runs/*/run.json and
/// summary.json); the plan of an accepted plan.json writes back to the same hash, and the merged
/// tables hold no non-finite number.
inline void check_plan_input(std::string_view data, const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  static const std::regex names("plan\\.json|scenario\\.yaml|runs/[0-9]{1,10}(\\.tmp)?/(run|summary)\\.json");
  write_files(dir, split_files(data), names);
  try {
    const engine::CampaignData campaign = engine::collect_campaign({dir});
    require(campaign.runs.size() == campaign.plan.run_count(), "a merge without every planned run");
    const nlohmann::json pj = engine::plan_to_json(campaign.plan);
    const engine::CampaignPlan again =
        engine::make_plan(campaign.plan.scenario_text, campaign.plan.scenario_file, engine::spec_from_json(pj));
    require(again.hash == campaign.plan.hash, "plan.json does not write back to the same plan hash");
    const auto stats = engine::cell_statistics(campaign);
    for (const std::string& table :
         {engine::campaign_csv(campaign), engine::cells_csv(campaign, stats), engine::timings_csv(campaign)}) {
      require(!has_non_finite_cell(table), "a merged table holds a non-finite number:\n" + table);
    }
    (void)engine::campaign_report(campaign, stats, {});
  } catch (const engine::CampaignMergeError& e) {
    // Missing or repeated runs are a fact of the set of folders, named by the plan hash.
    const std::string what = e.what();
    require(names_place(what, dir) || what.starts_with("cannot merge the campaign (plan hash "),
            "a merge error that names no file: " + what);
  } catch (const ContractViolation&) {
    throw;
  } catch (const std::exception& e) {
    violation(std::string("collect_campaign: exception outside CampaignMergeError: ") + e.what());
  }
}

}  // namespace hybridnav::fuzz
