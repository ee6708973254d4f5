#include "cli/commands.hpp"
#include "engine/robotarium_export.hpp"
#include "engine/robotarium_import.hpp"
#include "engine/run_folder.hpp"
#include "worlds/scenario_loader.hpp"

#include <cerrno>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

namespace hybridnav::cli {

namespace {

struct ImportOptions {
  std::string data;
  std::string scenario;
  std::string out;
  std::vector<std::string> sets;
  bool force{false};
  bool quiet{false};
};

}  // namespace

CommandRunner add_import_command(CLI::App& app) {
  auto opts = std::make_shared<ImportOptions>();
  CLI::App* cmd = app.add_subcommand("import", "Make a run folder from what another platform recorded (robotarium)");
  cmd->require_subcommand(1);
  CLI::App* rob = cmd->add_subcommand(
      "robotarium",
      "Make a run folder from the poses a Robotarium run returned (hybridnav_poses.npy of an exported\n"
      "script, real robots or rps): trajectory.csv, timeseries.csv (V, log b, k and the distances\n"
      "recomputed on the measured poses), events.csv and summary.json with the same metrics as\n"
      "`hybridnav run`, so that `hybridnav render` draws it and compares it with a simulated run.");
  rob->add_option("DATA", opts->data, "the poses (.npy, samples x 3 x N, every 0.033 s)")->required();
  rob->add_option("--scenario", opts->scenario, "the scenario that was exported")->required();
  rob->add_option("--set", opts->sets, "the --set overrides the export had (repeatable)")->allow_extra_args(false);
  rob->add_option("--out", opts->out, "the run folder (refused when not empty, unless --force)")->required();
  rob->add_flag("--force", opts->force, "replace a previous run in --out");
  rob->add_flag("--quiet", opts->quiet, "no report");
  return [opts]() {
    worlds::Scenario s;
    engine::ControllerSetup setup;
    engine::RobotariumPoses poses;
    try {
      std::vector<worlds::ScenarioOverride> overrides;
      for (const auto& o : opts->sets) overrides.push_back(worlds::parse_override(o));
      for (const auto& o : engine::robotarium_export_overrides()) overrides.push_back(worlds::parse_override(o));
      s = worlds::load_scenario_file(opts->scenario, overrides);
      setup = engine::build_controller(s);
    } catch (const worlds::ScenarioError& e) {
      std::cerr << e.what() << "\n";
      return static_cast<int>(kInvalidInput);
    } catch (const std::invalid_argument& e) {
      std::cerr << opts->scenario << ": error: " << e.what() << "\n";
      return static_cast<int>(kInvalidInput);
    }
    try {
      poses = engine::read_robotarium_poses(opts->data);
      if (poses.robots != s.robots.size()) {
        throw std::runtime_error(opts->data + ": holds poses of " + std::to_string(poses.robots) +
                                 " robots; the scenario " + opts->scenario + " has " + std::to_string(s.robots.size()));
      }
    } catch (const std::runtime_error& e) {
      std::cerr << "hybridnav import: error: " << e.what() << "\n";
      return static_cast<int>(kInvalidInput);
    }
    std::optional<engine::StagedRunFolder> folder;
    try {
      folder.emplace(opts->out, opts->force);
    } catch (const common::OutputError& e) {
      std::cerr << "hybridnav import: " << e.what() << "\n";
      return exit_code_for(e);
    } catch (const std::runtime_error& e) {  // RunFolderRefused, FolderBusy
      std::cerr << "hybridnav import: " << e.what() << "\n";
      return static_cast<int>(kInvalidInput);
    }
    engine::RunSettings settings;
    settings.out_dir = folder->staging();
    settings.force = true;
    settings.scenario_path = opts->scenario;
    engine::RunResult r;
    try {
      r = engine::import_robotarium(s, setup, poses, settings, opts->data);
      folder->commit();
    } catch (const common::OutputError& e) {
      std::cerr << "hybridnav import: " << e.what() << "; nothing was written to " << opts->out << "\n";
      return exit_code_for(e);
    } catch (const std::runtime_error& e) {
      std::cerr << "hybridnav import: error: " << e.what() << "\n";
      return static_cast<int>(kInvalidInput);
    }
    if (!opts->quiet) {
      const auto& j = r.summary;
      std::cerr << "hybridnav import: " << (r.ok ? "done" : "FAILED: " + r.error) << "\n  " << j.sim_time_s
                << " s of Robotarium poses; jumps " << j.jump_count << ", collisions "
                << (j.collisions ? std::to_string(*j.collisions) : "null") << ", final V "
                << (j.final_V ? nlohmann::json(*j.final_V).dump() : "null") << ", converged "
                << (j.converged ? "true" : "false") << "\n  outputs in " << opts->out << "/\n";
    }
    return r.ok ? static_cast<int>(kOk) : static_cast<int>(kFailure);
  };
}

}  // namespace hybridnav::cli
