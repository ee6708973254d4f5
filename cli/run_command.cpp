#include "cli/commands.hpp"
#include "common/file_output.hpp"
#include "common/number_text.hpp"
#include "engine/kinematic_loop.hpp"
#include "engine/physics_run.hpp"
#include "engine/run.hpp"
#include "engine/run_folder.hpp"
#include "engine/run_hints.hpp"
#include "engine/run_output.hpp"
#include "engine/run_pipeline.hpp"
#include "pictures/run_folder_pictures.hpp"
#include "view/live_run.hpp"
#include "worlds/scenario_loader.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

namespace hybridnav::cli {

namespace {

struct RunOptions {
  std::string file;
  std::string mode{"physics"};
  std::string out;
  bool force{false};
  bool quiet{false};
  std::vector<std::string> sets;
  double time_limit_s{0.0};
  bool live{false};
  double live_wait_s{0.0};
  std::string host{"127.0.0.1"};
  int port{0};
};

}  // namespace

CommandRunner add_run_command(CLI::App& app) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* cmd =
      app.add_subcommand("run",
                         "Run a scenario headless and write DIR/summary.json, trajectory.csv, events.csv and\n"
                         "scenario.yaml (the resolved scenario). Exits 0 when the run completed, 1 when it failed\n"
                         "(the summary says why), 2 for invalid input or an --out in use, 3 when a file could not be\n"
                         "written (--out is then left as it was).");
  cmd->add_option("SCENARIO", opts->file, "scenario file")->required();
  cmd->add_option("--mode", opts->mode, "physics (Bullet, the default) or kinematic (integrate f(x, k))")
      ->check(CLI::IsMember({"physics", "kinematic"}));
  cmd->add_option("--out", opts->out, "output folder (refused when not empty, unless --force)")->required();
  cmd->add_flag("--force", opts->force, "write into a non-empty --out, replacing a previous run's files");
  cmd->add_option("--set", opts->sets, "override a scenario key, e.g. --set noise.pose_sigma_m=0.01 (repeatable)")
      ->allow_extra_args(false);  // one KEY=VALUE per --set: a following SCENARIO stays positional
  cmd->add_option("--time-limit", opts->time_limit_s, "fail the run after this many wall-clock seconds")
      ->check(finite_non_negative());
  cmd->add_flag("--quiet", opts->quiet, "no progress line and no final report");
  cmd->add_flag("--live", opts->live,
                "serve the browser view (as hybridnav view) while the run runs, following every output sample;\n"
                "after the run it shows the finished run until Ctrl-C");
  cmd->add_option("--live-wait", opts->live_wait_s,
                  "with --live: wait up to this many seconds for a page to open before the run starts")
      ->check(finite_non_negative());
  cmd->add_option("--host", opts->host, "with --live: the address to listen on (default 127.0.0.1)");
  cmd->add_option("--port", opts->port, "with --live: the port (default: a free one)")->check(CLI::Range(1, 65535));
  return [opts, cmd]() {
    const engine::RunMode mode = opts->mode == "kinematic" ? engine::RunMode::Kinematic : engine::RunMode::Physics;
    worlds::Scenario s;
    engine::ControllerSetup setup;
    try {
      std::vector<worlds::ScenarioOverride> overrides;
      for (const auto& o : opts->sets) overrides.push_back(worlds::parse_override(o));
      s = worlds::load_scenario_file(opts->file, overrides);
      if (!opts->quiet) {
        for (const auto& w : s.load_warnings) std::cerr << w << "\n";
        // The mode actually run decides what is ignored (--mode, not the file).
        if (opts->mode == "kinematic") {
          if (const std::string w = worlds::kinematic_mode_warning(s); !w.empty()) std::cerr << w << "\n";
        }
      }
      setup = engine::build_controller(s);
      if (setup.tuning && !opts->quiet) {
        std::cerr << "controller.tuning: auto:\n";
        for (const auto& line : setup.tuning->reasons) std::cerr << "  " << line << "\n";
        for (const auto& c : setup.tuning->checks) std::cerr << "  " << c.summary << "\n";
      }
      // Physics inputs are checked before any stepping (overlaps, robots outside the arena, ...).
      engine::check_physical_setup(s, mode);
    } catch (const worlds::ScenarioError& e) {
      std::cerr << e.what() << "\n";
      return static_cast<int>(kInvalidInput);
    } catch (const std::invalid_argument& e) {
      std::cerr << opts->file << ": error: " << e.what() << "\n";
      return static_cast<int>(kInvalidInput);
    }
    // The run is written into a staging folder beside --out, under a lock on --out, and moved into
    // place when complete: --out is either absent, the previous run or the whole new run, even
    // when the process is killed or the disk fills (engine/run_pipeline.hpp).
    engine::RunRequest request;
    request.mode = mode;
    request.out = opts->out;
    request.force = opts->force;
    request.check_setup = false;  // checked above, with the scenario's errors
    request.pictures = pictures::draw_run_folder_pictures;
    request.settings.scenario_path = opts->file;
    request.settings.progress = !opts->quiet && isatty(STDERR_FILENO);
    request.settings.wall_time_limit_s = opts->time_limit_s;
    std::filesystem::path kept;
    request.kept_staging = &kept;
    std::unique_ptr<view::LiveRun> live;
    if (opts->live) {
      try {
        live = std::make_unique<view::LiveRun>(s, opts->out, view::ViewServerSettings{opts->host, opts->port});
      } catch (const view::ViewServerError& e) {
        std::cerr << "hybridnav run: " << e.what() << "\n";
        return static_cast<int>(kInvalidInput);
      }
      if (cmd->count("--host") && opts->host != "127.0.0.1") {
        std::cerr << "hybridnav run: --live listens on " << opts->host << ", not only 127.0.0.1\n";
      }
      std::cout << "hybridnav run: live view at " << live->url() << std::endl;
      if (opts->live_wait_s > 0.0 && !live->wait_for_viewer(opts->live_wait_s) && !opts->quiet) {
        std::cerr << "hybridnav run: no page opened within --live-wait " << opts->live_wait_s << " s; running\n";
      }
      request.settings.observers.push_back(live->observer());
      request.settings.cancel = live->cancel();
    }
    engine::PipelineResult result;
    try {
      result = engine::run_pipeline(s, setup, request);
    } catch (const common::OutputError& e) {
      // A folder that appeared at --out meanwhile is not replaced: the complete run stays in staging.
      std::cerr << "hybridnav run: " << e.what()
                << (!kept.empty() ? " (the complete run is in " + kept.string() + ")"
                                  : std::string("; nothing was written to ") + opts->out)
                << "\n";
      return exit_code_for(e);
    } catch (const std::runtime_error& e) {  // RunFolderRefused, FolderBusy
      std::cerr << "hybridnav run: " << e.what() << "\n";
      return static_cast<int>(kInvalidInput);
    }
    for (const auto& e : result.picture_errors) std::cerr << "hybridnav run: " << e << "\n";
    const engine::RunResult& r = result.run;
    const std::vector<std::string>& removed = result.replaced;
    const std::vector<std::filesystem::path>& snapshots = result.snapshots;
    const std::vector<std::filesystem::path>& plots = result.plots;
    if (!removed.empty() && !opts->quiet) {
      std::cerr << "hybridnav run: --force replaced " << removed.size() << " file(s) of the previous run in "
                << opts->out << "/:";
      for (std::size_t i = 0; i < removed.size() && i < 12; ++i) std::cerr << " " << removed[i];
      if (removed.size() > 12) std::cerr << " ...";
      std::cerr << "\n";
    }
    if (!opts->quiet) {
      const auto& j = r.summary;
      std::cerr << "hybridnav run: " << (r.ok ? "done" : "FAILED: " + r.error) << "\n"
                << "  " << engine::to_string(j.mode) << ", " << common::significant_text(j.sim_time_s, 6)
                << " s simulated in " << common::significant_text(j.wall_time_s, 3) << " s: real-time factor "
                << common::significant_text(j.real_time_factor, 3) << "\n  jumps " << j.jump_count << ", collisions "
                << (j.collisions ? std::to_string(*j.collisions) : "null") << ", final V "
                << (j.final_V ? common::significant_text(*j.final_V, 3) : "null") << ", farthest from target "
                << (j.final_target_distance_m ? common::distance_text(*j.final_target_distance_m) : std::string("null"))
                << ", converged " << (j.converged ? "true" : "false")
                << (j.convergence_tolerance_m ? " (tolerance " + common::distance_text(*j.convergence_tolerance_m) + ")"
                                              : std::string())
                << "\n";
      if (mode == engine::RunMode::Kinematic && s.kinematic.model == worlds::KinematicSettings::Model::Point &&
          !engine::kinematic_loop_is_sampled(s, setup)) {
        std::cerr << (s.kinematic.limit_speed
                          ? "  point model: P's velocity scaled to speed_fraction x v_max (kinematic.limit_speed)\n"
                          : "  point model: P moves at the unscaled f, without a speed limit "
                            "(kinematic.limit_speed: true scales it to speed_fraction x v_max)\n");
      }
      if (const auto hint = engine::next_step_hint(s, setup, r, opts->file, opts->mode)) {
        std::cerr << "  hint: " << hint->text << "\n  try:  " << hint->command << "\n";
      }
      std::cerr << "  outputs in " << opts->out << "/\n";
      for (const auto& p : snapshots) std::cerr << "  snapshot " << p.string() << "\n";
      for (const auto& p : plots) std::cerr << "  plot " << p.string() << "\n";
    }
    if (live) {
      live->finished();
      if (!live->interrupted()) {
        std::cerr << "hybridnav run: the live view shows the finished run at " << live->url() << " until Ctrl-C\n";
        live->wait_for_interrupt();
      }
    }
    return result.ok() ? static_cast<int>(kOk) : static_cast<int>(kFailure);
  };
}

}  // namespace hybridnav::cli
