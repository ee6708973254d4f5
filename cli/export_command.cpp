#include "cli/commands.hpp"
#include "engine/robotarium_export.hpp"
#include "worlds/scenario_loader.hpp"

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>

namespace hybridnav::cli {

namespace {

struct ExportOptions {
  std::string file;
  std::string out;
  std::vector<std::string> sets;
  bool force{false};
  bool quiet{false};
};

}  // namespace

CommandRunner add_export_command(CLI::App& app) {
  auto opts = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand("export", "Write a scenario's controller for another platform (robotarium)");
  cmd->require_subcommand(1);
  CLI::App* rob = cmd->add_subcommand(
      "robotarium",
      "Write DIR/main.py, a Robotarium submission (numpy and rps only) that runs the scenario's controller\n"
      "as `hybridnav design` resolves it, on the robots stepped as the Robotarium steps them\n"
      "(kinematic.model=unicycle, kinematic.integrator=robotarium). It saves hybridnav_poses.npy and\n"
      "hybridnav_log.npy for `hybridnav import robotarium`. Exports every controller.type but external:\n"
      "hybrid (product or local barrier, as tuning: auto picks; every velocity_scaling, barrier_bounded\n"
      "included), barrier_certificate (pipelines hybridnav, robotarium and robotarium_unicycle, with or\n"
      "without obstacles) and orca. Exits 2, writing nothing, when the scenario has no export: more than\n"
      "20 robots, outside the Robotarium's boundaries, a start the initialization drive cannot reach, a\n"
      "control period other than 0.033 s, controller.type external, estimation.pose_filter or\n"
      "estimation.wheel_calibration (docs/robotarium.md).");
  rob->add_option("SCENARIO", opts->file, "scenario file")->required();
  rob->add_option("--out", opts->out, "output folder (created; an existing main.py is replaced only with --force)")
      ->required();
  rob->add_option("--set", opts->sets, "override a scenario key, e.g. --set timing.duration_s=60 (repeatable)")
      ->allow_extra_args(false);
  rob->add_flag("--force", opts->force, "replace DIR/main.py");
  rob->add_flag("--quiet", opts->quiet, "no report");
  return [opts]() {
    namespace fs = std::filesystem;
    const auto start = std::chrono::steady_clock::now();
    engine::RobotariumExport ex;
    try {
      std::vector<worlds::ScenarioOverride> overrides;
      for (const auto& o : opts->sets) overrides.push_back(worlds::parse_override(o));
      for (const auto& o : engine::robotarium_export_overrides()) overrides.push_back(worlds::parse_override(o));
      const worlds::Scenario s = worlds::load_scenario_file(opts->file, overrides);
      const engine::ControllerSetup setup = engine::build_controller(s);
      ex = engine::export_robotarium(s, setup, fs::path(opts->file).filename().string());
    } catch (const worlds::ScenarioError& e) {
      std::cerr << e.what() << "\n";
      return static_cast<int>(kInvalidInput);
    } catch (const engine::ExportRefused& e) {
      std::cerr << opts->file << ": error: no Robotarium export: " << e.what() << "\n";
      return static_cast<int>(kInvalidInput);
    } catch (const std::invalid_argument& e) {
      std::cerr << opts->file << ": error: " << e.what() << "\n";
      return static_cast<int>(kInvalidInput);
    }
    const fs::path out(opts->out);
    const fs::path main_py = out / "main.py";
    std::error_code ec;
    if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
      std::cerr << "hybridnav export: " << opts->out << " is not a folder\n";
      return static_cast<int>(kInvalidInput);
    }
    if (fs::exists(main_py, ec) && !opts->force) {
      std::cerr << "hybridnav export: " << main_py.string() << " exists (--force replaces it)\n";
      return static_cast<int>(kInvalidInput);
    }
    fs::create_directories(out, ec);
    if (ec) {
      std::cerr << "hybridnav export: cannot create " << opts->out << ": " << ec.message() << "\n";
      return static_cast<int>(kInvalidInput);
    }
    common::write_file_atomically(main_py, ex.main_py);
    if (!opts->quiet) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::cerr << "hybridnav export: wrote " << main_py.string() << " (" << ex.iterations << " iterations of 0.033 s, "
                << ex.main_py.size() << " bytes, " << wall << " s)\n";
      for (const auto& n : ex.notes) std::cerr << "  note: " << n << "\n";
      std::cerr << "  check it in rps: cd " << opts->out
                << " && MPLBACKEND=Agg PYTHONPATH=path/to/robotarium_python_simulator python3 main.py\n";
    }
    return static_cast<int>(kOk);
  };
}

}  // namespace hybridnav::cli
