#pragma once
// Running a campaign's runs (docs/campaigns.md): the runs of one shard in a thread pool, each in
// its own folder DIR/runs/NNNNNN/, written under DIR/runs/NNNNNN.tmp/ and renamed when complete.
// A run folder holds run.json (plan hash, index, cell, seed, parameters, perturbation) and the
// run's outputs (summary.json, trajectory.csv, events.csv, scenario.yaml). Finished runs of the
// same plan are skipped, so an interrupted campaign resumes where it stopped.

#include "engine/campaigns/campaign_plan.hpp"
#include "engine/run_summary.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace hybridnav::engine {

/// The marker file of a campaign folder hybridnav made.
inline constexpr std::string_view kCampaignMarkerFile = ".hybridnav-campaign";

/// Writes DIR/plan.json, DIR/scenario.yaml (the scenario's bytes) and the marker, and creates
/// DIR/runs/. A DIR whose plan.json has another plan hash, or a non-empty DIR without plan.json,
/// is refused (std::runtime_error) unless force; with force the other campaign's files are
/// removed when hybridnav made the folder (files that are not a campaign's are left alone; in
/// runs/ only what hybridnav wrote into its run folders). Several shards may share one DIR.
/// Returns what force removed of another campaign (paths relative to dir; empty otherwise);
/// kept, when given, receives a user's files it left in those run folders.
std::vector<std::string> prepare_campaign_directory(const CampaignPlan& plan, const std::filesystem::path& dir,
                                                    bool force, std::vector<std::string>* kept = nullptr);

/// Whether DIR/runs/<name> holds a finished run of this plan (run.json with the plan's hash and
/// the index, and a summary.json). With retry_failed, failed runs do not count as finished.
bool run_is_finished(const CampaignPlan& plan, const std::filesystem::path& dir, std::size_t index,
                     bool retry_failed = false);

/// Runs one planned run into out_dir (created; must not exist or be empty) and writes run.json.
/// Never throws for a failing run: an infeasible start (scenario or controller error), a time
/// limit, a non-finite state or a cancel end in a summary with "status": "failed" and "error".
/// Throws std::runtime_error only when out_dir cannot be written. Returns the summary.
RunSummary execute_planned_run(const CampaignPlan& plan, std::size_t index, const std::filesystem::path& out_dir,
                               double time_limit_s, const std::atomic<bool>* cancel, const std::string& shard_text);

/// What run_campaign reports as it goes (after each finished run, from one thread at a time).
struct CampaignProgress {
  std::size_t shard_runs{0};    ///< runs of the plan in this shard
  std::size_t already_done{0};  ///< skipped because they were finished before
  std::size_t to_run{0};        ///< runs this call executes
  std::size_t done{0};          ///< of to_run, finished so far
  std::size_t failed{0};        ///< of done, with "status": "failed"
  std::size_t last_index{0};    ///< the run that just finished
  bool last_failed{false};
  std::string last_error;
};

/// How to run a campaign (the plan decides what).
struct CampaignSettings {
  std::filesystem::path dir;
  unsigned threads{1};
  Shard shard{};
  double time_limit_s{0.0};                  ///< per run, wall-clock seconds (0: none); not part of the plan
  bool retry_failed{false};                  ///< rerun failed runs instead of skipping them
  bool keep_trajectories{true};              ///< false: trajectory.csv is deleted from each run folder
  const std::atomic<bool>* cancel{nullptr};  ///< set (e.g. from a signal handler) to stop early
  std::function<void(const CampaignProgress&)> on_progress{};
};

/// The outcome of run_campaign.
struct CampaignRunReport {
  std::size_t shard_runs{0};
  std::size_t already_done{0};
  std::size_t ran{0};             ///< runs finished and committed now
  std::size_t failed{0};          ///< of ran, failed
  std::size_t abandoned{0};       ///< started but cancelled: not committed, they run again on resume
  bool complete{false};           ///< every run of the shard is finished
  std::vector<std::string> kept;  ///< a user's files in the run folders rerun now, left in place
};

/// Runs the shard's unfinished runs in options.threads threads (the campaign folder must have been
/// prepared). Each run holds the lock of its folder: a run that another process (a second sweep
/// into the same folder) is running is waited for and taken as it finished. Throws
/// common::OutputError when a run folder cannot be written (no half-written run is left) and
/// RunFolderRefused when a run folder is in the way, after the other threads stopped.
CampaignRunReport run_campaign(const CampaignPlan& plan, const CampaignSettings& options);

/// Whether a summary counts as a success: status "ok", converged, collisions == 0, and (when
/// present) contacts_robot_robot == 0 and contacts_robot_obstacle == 0.
bool run_succeeded(const RunSummary& summary);

/// Reads a JSON file (throws std::runtime_error naming the file).
nlohmann::json read_json_file(const std::filesystem::path& path);

}  // namespace hybridnav::engine
