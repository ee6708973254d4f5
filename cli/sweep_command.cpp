#include "cli/commands.hpp"
#include "common/file_output.hpp"
#include "common/text_file.hpp"
#include "engine/campaigns/campaign_merge.hpp"
#include "engine/campaigns/campaign_plan.hpp"
#include "engine/campaigns/campaign_runner.hpp"
#include "pictures/campaign_plots.hpp"

#include <sched.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

namespace hybridnav::cli {

namespace {

namespace fs = std::filesystem;

struct SweepOptions {
  std::string file;
  std::vector<std::string> sets;
  std::size_t runs{0};
  std::uint64_t seed{0};
  std::string out;
  unsigned jobs{0};
  std::string shard;
  std::string mode{"physics"};
  double perturb_poses_m{0.0};
  double perturb_heading_rad{0.0};
  double time_limit_s{0.0};
  bool force{false};
  bool retry_failed{false};
  bool drop_trajectories{false};
  bool quiet{false};
  bool dry_run{false};
  std::string plot_x;
  std::string plot_size{"960x600"};
  bool no_plots{false};
};

std::atomic<bool> g_stop{false};

extern "C" void on_stop_signal(int sig) {
  g_stop.store(true);
  std::signal(sig, SIG_DFL);  // a second signal ends the process at once
}

unsigned available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    const int n = CPU_COUNT(&set);
    if (n > 0) return static_cast<unsigned>(n);
  }
  return std::max(1U, std::thread::hardware_concurrency());
}

std::string format_duration(double s) {
  if (!(s >= 0) || s > 1e8) return "?";
  const long t = static_cast<long>(s + 0.5);
  char buf[32];
  if (t >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  } else if (t >= 60) {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lds", t);
  }
  return buf;
}

// A progress bar with an ETA on a terminal; otherwise a plain line at every tenth.
class ProgressPrinter {
 public:
  ProgressPrinter(bool enabled, bool tty) : enabled_(enabled), tty_(tty) {}

  void update(const engine::CampaignProgress& p) {
    if (!enabled_ || p.to_run == 0) return;
    const auto now = std::chrono::steady_clock::now();
    if (!started_) {
      start_ = now;
      started_ = true;
    }
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double eta = p.done > 0 ? elapsed / static_cast<double>(p.done) * static_cast<double>(p.to_run - p.done) : -1;
    const bool last = p.done == p.to_run;
    if (tty_) {
      if (!last && p.done > 0 && std::chrono::duration<double>(now - last_print_).count() < 0.1) return;
      last_print_ = now;
      constexpr int width = 30;
      const int filled = static_cast<int>(width * static_cast<double>(p.done) / static_cast<double>(p.to_run));
      std::string bar(static_cast<std::size_t>(filled), '#');
      bar.append(static_cast<std::size_t>(width - filled), '-');
      char line[256];
      std::snprintf(line, sizeof line, "\r  [%s] %zu/%zu runs %5.1f %%  %zu failed  %s %s   ", bar.c_str(), p.done,
                    p.to_run, 100.0 * static_cast<double>(p.done) / static_cast<double>(p.to_run), p.failed,
                    last ? "in" : "ETA", format_duration(last ? elapsed : eta).c_str());
      std::cerr << line << (last ? "\n" : "") << std::flush;
      open_ = !last;
      return;
    }
    const std::size_t tenth = p.done * 10 / p.to_run;
    if (p.done == 0 || (tenth == last_tenth_ && !last)) return;
    last_tenth_ = tenth;
    std::cerr << "hybridnav sweep: " << p.done << "/" << p.to_run << " runs (" << (100 * p.done / p.to_run) << " %), "
              << p.failed << " failed, " << (last ? "in " + format_duration(elapsed) : "ETA " + format_duration(eta))
              << "\n";
  }

  /// Ends an unfinished bar line (after an interruption).
  void close() {
    if (open_) std::cerr << "\n";
    open_ = false;
  }

 private:
  bool open_{false};
  bool enabled_;
  bool tty_;
  bool started_{false};
  std::chrono::steady_clock::time_point start_{}, last_print_{};
  std::size_t last_tenth_{0};
};

}  // namespace

CommandRunner add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Run a robustness campaign: a grid over scenario keys (--set KEY=V1,V2,...), --runs seeds per cell,\n"
      "optional random perturbation of the initial poses. Runs go to DIR/runs/NNNNNN/ (an interrupted sweep\n"
      "resumes: rerun the same command); without sharding the folder is then merged (campaign.csv,\n"
      "report.md, plots). Exit 0 when every run of the shard finished (failed runs included), 1 when\n"
      "interrupted or a folder cannot be written, 2 for invalid input. See docs/campaigns.md.");
  cmd->add_option("SCENARIO", o->file, "scenario file")->required();
  cmd->add_option("--set", o->sets,
                  "sweep a scenario key over comma-separated values, e.g. --set noise.pose_sigma_m=0,0.01,0.02 "
                  "(repeatable: the grid is the cartesian product; one value just overrides)")
      ->allow_extra_args(false);  // one KEY=V1,V2,... per --set: a following SCENARIO stays positional
  cmd->add_option("--runs", o->runs, "runs (seeds) per grid cell")->required()->check(CLI::Range(1, 1000000000));
  cmd->add_option("--seed", o->seed, "base seed; run i gets seed splitmix64(base + (i + 1) * golden)")
      ->required()
      ->check(unsigned_64());
  cmd->add_option("--out", o->out, "campaign folder")->required();
  cmd->add_option("-j,--jobs", o->jobs, "threads (default: the cores this process may use)")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--shard", o->shard,
                  "run only the runs i, i+n, i+2n, ... (i from 0 to n-1); default: from SLURM_ARRAY_TASK_ID and "
                  "SLURM_ARRAY_TASK_COUNT when set, else all");
  cmd->add_option("--mode", o->mode, "physics (the default) or kinematic")
      ->check(CLI::IsMember({"physics", "kinematic"}));
  cmd->add_option(
         "--perturb-poses", o->perturb_poses_m,
         "add Gaussian noise of this sigma (m) to every robot's initial x_m and y_m, drawn from the run's seed")
      ->check(finite_non_negative());
  cmd->add_option("--perturb-heading", o->perturb_heading_rad,
                  "add Gaussian noise of this sigma (rad) to every robot's initial theta_rad")
      ->check(finite_non_negative());
  cmd->add_option("--time-limit", o->time_limit_s, "fail a run after this many wall-clock seconds (0: none)")
      ->check(finite_non_negative());
  cmd->add_flag("--force", o->force, "discard another campaign found in --out");
  cmd->add_flag("--retry-failed", o->retry_failed, "rerun the failed runs of a previous (interrupted) sweep");
  cmd->add_flag("--drop-trajectories", o->drop_trajectories, "delete each run's trajectory.csv (saves disk space)");
  cmd->add_flag("--dry-run", o->dry_run, "print the plan (cells, runs, hash, shard) on stdout and write nothing");
  cmd->add_option("--plot-x", o->plot_x, "swept key on the success plot's x axis (default: the first noise.* key)");
  cmd->add_option("--plot-size", o->plot_size, "size of the plots, WxH px (default 960x600)");
  cmd->add_flag("--no-plots", o->no_plots, "write no PNG plots");
  cmd->add_flag("--quiet", o->quiet, "no progress and no report lines");
  // A later --runs, --seed, --mode, ... wins (so that scripts/sweep.sbatch can take overrides).
  for (const char* name : {"--runs", "--seed", "--jobs", "--mode", "--perturb-poses", "--perturb-heading",
                           "--time-limit", "--plot-x", "--plot-size"}) {
    cmd->get_option(name)->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  }

  return [o]() {
    const char* me = "hybridnav sweep: ";
    // A user's files in run folders that were rerun: left where they were, and said so.
    const auto print_kept = [&](const std::vector<std::string>& kept) {
      if (kept.empty() || o->quiet) return;
      std::cerr << me << "left " << kept.size() << " file(s) of yours in place (hybridnav did not make them):";
      for (std::size_t i = 0; i < kept.size() && i < 12; ++i) std::cerr << " " << kept[i];
      if (kept.size() > 12) std::cerr << " ...";
      std::cerr << "\n";
    };
    engine::CampaignPlan plan;
    engine::Shard shard;
    std::string shard_source;
    pictures::CampaignPlotSettings plots;
    try {
      engine::SweepSettings spec;
      for (const auto& s : o->sets) spec.axes.push_back(engine::parse_sweep_axis(s));
      spec.runs_per_cell = o->runs;
      spec.base_seed = o->seed;
      spec.mode = o->mode == "kinematic" ? engine::RunMode::Kinematic : engine::RunMode::Physics;
      spec.perturb_pose_sigma_m = o->perturb_poses_m;
      spec.perturb_heading_sigma_rad = o->perturb_heading_rad;
      plan = engine::make_plan(common::read_text_file(o->file), fs::path(o->file).filename().string(), std::move(spec));
      engine::validate_plan_scenarios(plan);
      plots.enabled = !o->no_plots;
      plots.size = pictures::parse_plot_size(o->plot_size);
      plots.x_key = o->plot_x;
      (void)engine::success_plot_axis(plan, plots.x_key);
      if (!o->shard.empty()) {
        shard = engine::parse_shard(o->shard);
        shard_source = "--shard";
      } else if (auto s = engine::shard_from_slurm([](const char* name) { return std::getenv(name); })) {
        shard = *s;
        shard_source = "SLURM_ARRAY_TASK_ID=" + std::string(std::getenv("SLURM_ARRAY_TASK_ID"));
      }
    } catch (const worlds::ScenarioError& e) {
      std::cerr << e.what() << "\n";
      return static_cast<int>(kInvalidInput);
    } catch (const std::exception& e) {
      std::cerr << me << e.what() << "\n";
      return static_cast<int>(kInvalidInput);
    }
    std::size_t shard_runs = 0;
    for (std::size_t i = shard.index; i < plan.run_count(); i += shard.count) ++shard_runs;
    const unsigned threads = o->jobs > 0 ? o->jobs : available_cores();
    std::ostream& info = o->dry_run ? std::cout : std::cerr;
    if (!o->quiet || o->dry_run) {
      info << me << plan.scenario_file << ", " << plan.cell_count << " cell(s) x " << plan.spec.runs_per_cell
           << " run(s) = " << plan.run_count() << " runs, " << engine::to_string(plan.spec.mode) << " mode, plan hash "
           << plan.hash << "\n";
      if (shard.count > 1) {
        info << "  shard " << shard.text() << " (from " << shard_source << "): " << shard_runs << " runs\n";
      }
    }
    if (o->dry_run) {
      for (std::size_t c = 0; c < plan.cell_count && c < 50; ++c) {
        info << "  cell " << c << ":";
        const auto values = plan.cell_values(c);
        for (std::size_t a = 0; a < values.size(); ++a) info << " " << plan.spec.axes[a].key << "=" << values[a];
        info << " (runs " << c * plan.spec.runs_per_cell << "-" << (c + 1) * plan.spec.runs_per_cell - 1 << ")\n";
      }
      if (plan.cell_count > 50) info << "  ... " << plan.cell_count - 50 << " more cells\n";
      return static_cast<int>(kOk);
    }
    const fs::path dir = o->out;
    try {
      std::vector<std::string> kept;
      const std::vector<std::string> removed = engine::prepare_campaign_directory(plan, dir, o->force, &kept);
      print_kept(kept);
      if (!removed.empty()) {
        std::cerr << "hybridnav sweep: --force discarded another campaign in " << dir.string() << ": removed "
                  << removed.size() << " of its files and run folders:";
        for (std::size_t i = 0; i < removed.size() && i < 12; ++i) std::cerr << " " << removed[i];
        if (removed.size() > 12) std::cerr << " ...";
        std::cerr << "\n";
      }
    } catch (const common::OutputError& e) {
      std::cerr << me << e.what() << "\n";
      return exit_code_for(e);
    } catch (const std::exception& e) {
      std::cerr << me << e.what() << "\n";
      return static_cast<int>(kInvalidInput);
    }

    ProgressPrinter printer(!o->quiet, isatty(STDERR_FILENO) != 0);
    engine::CampaignSettings options;
    options.dir = dir;
    options.threads = threads;
    options.shard = shard;
    options.time_limit_s = o->time_limit_s;
    options.retry_failed = o->retry_failed;
    options.keep_trajectories = !o->drop_trajectories;
    options.cancel = &g_stop;
    bool announced = false;
    options.on_progress = [&](const engine::CampaignProgress& p) {
      if (!announced && !o->quiet) {
        announced = true;
        std::cerr << "  " << p.to_run << " to run";
        if (p.already_done > 0) std::cerr << " (" << p.already_done << " finished before: skipped)";
        std::cerr << ", " << std::min<std::size_t>(threads, std::max<std::size_t>(p.to_run, 1)) << " thread(s)\n";
      }
      printer.update(p);
    };
    g_stop = false;
    auto old_int = std::signal(SIGINT, on_stop_signal);
    auto old_term = std::signal(SIGTERM, on_stop_signal);
    engine::CampaignRunReport report;
    const auto start = std::chrono::steady_clock::now();
    try {
      report = engine::run_campaign(plan, options);
    } catch (const std::exception& e) {
      printer.close();
      std::signal(SIGINT, old_int);
      std::signal(SIGTERM, old_term);
      const auto* io = dynamic_cast<const common::OutputError*>(&e);
      std::cerr << me << e.what()
                << (io ? "; the runs finished before are kept, none is half-written: rerun the same command to resume"
                       : "")
                << "\n";
      return io ? exit_code_for(*io) : static_cast<int>(kFailure);
    }
    printer.close();
    std::signal(SIGINT, old_int);
    std::signal(SIGTERM, old_term);
    print_kept(report.kept);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!report.complete) {
      std::cerr << me << "interrupted: " << report.already_done + report.ran << " of " << report.shard_runs
                << " runs of the shard are finished (kept); rerun the same command to resume\n";
      return static_cast<int>(kFailure);
    }
    if (!o->quiet) {
      std::cerr << me << report.ran << " run(s) in " << format_duration(wall) << ", " << report.failed << " failed";
      if (report.already_done > 0) std::cerr << "; " << report.already_done << " finished before";
      std::cerr << "\n";
    }
    if (shard.count > 1) {
      if (!o->quiet) {
        std::cerr << me << "shard " << shard.text() << " done in " << dir.string()
                  << "/; when every shard is done, merge them: hybridnav merge SHARD_DIR... --out MERGED\n";
      }
      return static_cast<int>(kOk);
    }
    try {
      const auto data = pictures::merge_campaign({dir}, dir, plots);
      if (!o->quiet) {
        std::size_t ok = 0;
        for (const auto& r : data.runs) ok += engine::run_succeeded(r.summary) ? 1 : 0;
        std::cerr << me << ok << " of " << data.runs.size() << " runs succeeded; wrote " << dir.string()
                  << "/campaign.csv, cells.csv, timings.csv, report.md" << (plots.enabled ? ", plots" : "") << "\n";
      }
    } catch (const engine::CampaignMergeError& e) {
      std::cerr << me << e.what() << "\n";
      return static_cast<int>(kFailure);
    } catch (const common::OutputError& e) {
      std::cerr << me << "cannot write the campaign outputs: " << e.what() << "\n";
      return exit_code_for(e);
    } catch (const std::exception& e) {
      std::cerr << me << "cannot write the campaign outputs: " << e.what() << "\n";
      return static_cast<int>(kFailure);
    }
    return static_cast<int>(kOk);
  };
}

}  // namespace hybridnav::cli
