#include "cli/commands.hpp"
#include "common/file_output.hpp"
#include "engine/campaigns/campaign_merge.hpp"
#include "engine/campaigns/campaign_runner.hpp"
#include "pictures/campaign_plots.hpp"

#include <iostream>
#include <memory>

namespace hybridnav::cli {

namespace {

struct MergeOptions {
  std::vector<std::string> dirs;
  std::string out;
  std::string plot_x;
  std::string plot_size{"960x600"};
  bool no_plots{false};
  bool quiet{false};
};

}  // namespace

CommandRunner add_merge_command(CLI::App& app) {
  auto o = std::make_shared<MergeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "merge",
      "Merge the folders of a campaign's shards: checks that every planned run is present exactly once\n"
      "with the same plan hash, then writes campaign.csv (one row per run, no wall-clock columns),\n"
      "cells.csv, timings.csv, report.md, success_rate.png and min_distance.png into --out (default:\n"
      "the first DIR). Exit 0 when merged, 2 when the folders are refused (missing, duplicate or\n"
      "mismatched runs), 1 when the outputs cannot be written. See docs/campaigns.md.");
  cmd->add_option("DIR", o->dirs, "campaign folders (shards) written by hybridnav sweep")->required();
  cmd->add_option("--out", o->out, "folder for the merged outputs (default: the first DIR)");
  cmd->add_option("--plot-x", o->plot_x, "swept key on the success plot's x axis (default: the first noise.* key)");
  cmd->add_option("--plot-size", o->plot_size, "size of the plots, WxH px (default 960x600)");
  cmd->add_flag("--no-plots", o->no_plots, "write no PNG plots");
  cmd->add_flag("--quiet", o->quiet, "no report line");
  return [o]() {
    const char* me = "hybridnav merge: ";
    pictures::CampaignPlotSettings plots;
    std::vector<std::filesystem::path> dirs(o->dirs.begin(), o->dirs.end());
    const std::filesystem::path out = o->out.empty() ? dirs.front() : std::filesystem::path(o->out);
    engine::CampaignData data;
    try {
      plots.enabled = !o->no_plots;
      plots.size = pictures::parse_plot_size(o->plot_size);
      plots.x_key = o->plot_x;
      data = pictures::merge_campaign(dirs, out, plots);
    } catch (const engine::CampaignMergeError& e) {
      std::cerr << me << e.what() << "\n";
      return static_cast<int>(kInvalidInput);
    } catch (const std::invalid_argument& e) {
      std::cerr << me << e.what() << "\n";
      return static_cast<int>(kInvalidInput);
    } catch (const common::OutputError& e) {
      std::cerr << me << e.what() << "\n";
      return exit_code_for(e);
    } catch (const std::exception& e) {
      std::cerr << me << e.what() << "\n";
      return static_cast<int>(kFailure);
    }
    if (!o->quiet) {
      std::size_t ok = 0, failed = 0;
      for (const auto& r : data.runs) {
        ok += engine::run_succeeded(r.summary) ? 1 : 0;
        failed += r.summary.ok() ? 0 : 1;
      }
      std::cerr << me << data.runs.size() << " runs from " << dirs.size() << " folder(s), plan hash " << data.plan.hash
                << ": " << ok << " succeeded, " << failed << " failed\n  wrote " << out.string()
                << "/campaign.csv, cells.csv, timings.csv, report.md"
                << (plots.enabled ? ", success_rate.png, min_distance.png" : "") << "\n";
    }
    return static_cast<int>(kOk);
  };
}

}  // namespace hybridnav::cli
