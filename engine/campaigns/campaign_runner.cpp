#include "engine/campaigns/campaign_runner.hpp"

#include "common/file_output.hpp"
#include "common/folder_lock.hpp"
#include "common/text_file.hpp"
#include "engine/controller_setup.hpp"
#include "engine/run_folder.hpp"
#include "engine/run_output.hpp"
#include "engine/run_pipeline.hpp"
#include "worlds/scenario_loader.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <thread>

namespace hybridnav::engine {

namespace fs = std::filesystem;

namespace {

// Files and folders a campaign writes into DIR (removed by prepare_campaign_directory with force).
const char* const kCampaignEntries[] = {"plan.json",
                                        "scenario.yaml",
                                        "runs",
                                        "campaign.csv",
                                        "cells.csv",
                                        "timings.csv",
                                        "report.md",
                                        "success_rate.png",
                                        "min_distance.png",
                                        "controllers_success_rate.png",
                                        "controllers_min_pair_distance.png",
                                        "controllers_time_to_converge.png",
                                        "controllers_saturation_fraction.png",
                                        "controllers_mean_speed.png"};

void remove_or_throw(const fs::path& p) {
  std::error_code ec;
  fs::remove_all(p, ec);
  if (ec) throw std::runtime_error("cannot remove " + p.string() + ": " + ec.message());
}

// Removes from runs/ only what a campaign made: its staging folders (NNNNNN.tmp) and the run
// outputs of its run folders (NNNNNN with the marker); a user's files there stay, and so do their
// folders (kept receives them), and runs/ too then.
void remove_run_folders(const fs::path& runs, std::vector<std::string>& removed, std::vector<std::string>& kept) {
  std::error_code ec;
  if (!fs::is_directory(runs, ec)) return;
  std::vector<fs::path> ours;
  for (const auto& e : fs::directory_iterator(runs, ec)) {
    std::string name = e.path().filename().string();
    if (name.ends_with(".tmp")) name.resize(name.size() - 4);
    const bool digits =
        !name.empty() && std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (digits && e.is_directory(ec) && is_hybridnav_run_folder(e.path())) ours.push_back(e.path());
  }
  std::sort(ours.begin(), ours.end());
  for (const auto& p : ours) {
    const std::string rel = "runs/" + p.filename().string() + "/";
    for (const auto& f : foreign_entries(p)) kept.push_back(rel + f);
    remove_run_outputs(p);
    if (fs::is_empty(p, ec)) remove_or_throw(p);
    removed.push_back(rel);
  }
  if (fs::is_empty(runs, ec)) remove_or_throw(runs);
}

// The summary of a run that could not start (scenario or controller error): failed, with the
// metrics null or empty.
RunSummary setup_failure_summary(const CampaignPlan& plan, const PlannedRun& r, const worlds::Scenario* s,
                                 const std::string& error, double wall_s) {
  RunSummary j;
  j.scenario = s != nullptr ? s->name : plan.scenario_file;
  j.scenario_file = plan.scenario_file;
  j.mode = plan.spec.mode;
  if (s != nullptr) j.controller = s->controller.type;
  j.seed = r.seed;
  j.status = RunStatus::Failed;
  j.error = error;
  j.failure_stage = "setup";
  j.robots = s != nullptr ? s->robots.size() : 0;
  j.sim_time_s = 0.0;
  j.wall_time_s = wall_s;
  j.real_time_factor = 0.0;
  j.jump_count = 0;
  j.converged = false;
  return j;
}

// Whether dir holds anything but a campaign's own entries (and their temporary files): another
// shard sharing the folder may have created runs/ before writing plan.json.
bool has_foreign_entries(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    bool ours = name.starts_with("plan.json.tmp.") || name.starts_with("scenario.yaml.tmp.") ||
                name.starts_with(std::string(kCampaignMarkerFile)) ||
                (name.starts_with(".") && name.ends_with(".lock"));
    for (const char* c : kCampaignEntries) ours = ours || name == c;
    if (!ours) return true;
  }
  return false;
}

}  // namespace

nlohmann::json read_json_file(const fs::path& path) {
  const std::string text = common::read_text_file(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path.string() + " is not valid JSON: " + e.what());
  }
}

std::vector<std::string> prepare_campaign_directory(const CampaignPlan& plan, const fs::path& dir, bool force,
                                                    std::vector<std::string>* kept) {
  std::vector<std::string> removed;
  std::vector<std::string> kept_here;
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw std::runtime_error("--out " + dir.string() + " exists and is not a folder");
    const fs::path plan_file = dir / "plan.json";
    bool other = false;
    std::string why;
    if (fs::exists(plan_file, ec)) {
      std::string hash;
      try {
        hash = read_plan_file(plan_file).plan_hash;
      } catch (const std::exception&) {
        hash = "unreadable";
      }
      if (hash != plan.hash) {
        other = true;
        why = dir.string() + " holds another campaign (plan hash " + hash + "; this sweep's plan hash is " + plan.hash +
              ": different scenario, --set, --runs, --seed, --mode or perturbation)";
      }
    } else if (has_foreign_entries(dir)) {
      other = true;
      why = "--out " + dir.string() + " is not empty and holds no campaign (no plan.json)";
    }
    if (other && !force) throw std::runtime_error(why + "; choose another --out, or pass --force to discard it");
    if (other && fs::exists(plan_file, ec) && !fs::exists(dir / kCampaignMarkerFile, ec)) {
      throw std::runtime_error(why + "; it was not made by hybridnav (no " + std::string(kCampaignMarkerFile) +
                               "), so --force discards nothing in it: choose another --out");
    }
    if (other) {
      for (const char* name : kCampaignEntries) {
        if (std::string_view(name) == "runs") {
          remove_run_folders(dir / name, removed, kept_here);
        } else if (fs::is_regular_file(dir / name, ec)) {
          remove_or_throw(dir / name);
          removed.push_back(name);
        }
      }
    }
  } else {
    fs::create_directories(dir, ec);
    if (ec) throw common::OutputError("create", dir, ec.value());
  }
  fs::create_directories(dir / "runs", ec);
  if (ec) throw common::OutputError("create", dir / "runs", ec.value());
  write_file_atomically(dir / kCampaignMarkerFile,
                        "A campaign folder made by hybridnav (docs/campaigns.md). --force and resumed sweeps\n"
                        "replace only the files hybridnav wrote here; anything else of yours stays.\n");
  write_file_atomically(dir / "scenario.yaml", plan.scenario_text);
  write_file_atomically(dir / "plan.json", plan_to_json(plan).dump(1) + "\n");
  if (kept != nullptr) *kept = std::move(kept_here);
  return removed;
}

bool run_is_finished(const CampaignPlan& plan, const fs::path& dir, std::size_t index, bool retry_failed) {
  const fs::path run_dir = dir / "runs" / run_dir_name(index, plan.run_count());
  std::error_code ec;
  if (!fs::exists(run_dir / "run.json", ec) || !fs::exists(run_dir / "summary.json", ec)) return false;
  try {
    const auto rj = read_json_file(run_dir / "run.json");
    if (rj.value("plan_hash", std::string()) != plan.hash) return false;
    if (!rj.contains("index") || !rj["index"].is_number_unsigned() || rj["index"].get<std::size_t>() != index)
      return false;
    if (retry_failed && !read_run_summary(run_dir / "summary.json").ok()) return false;
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

RunSummary execute_planned_run(const CampaignPlan& plan, std::size_t index, const fs::path& out_dir,
                               double time_limit_s, const std::atomic<bool>* cancel, const std::string& shard_text) {
  const PlannedRun r = plan.run(index);
  prepare_run_directory(out_dir, false);

  nlohmann::json rj;
  rj["plan_hash"] = plan.hash;
  rj["index"] = r.index;
  rj["cell"] = r.cell;
  rj["replicate"] = r.replicate;
  rj["seed"] = r.seed;
  nlohmann::json params = nlohmann::json::object();
  const auto values = plan.cell_values(r.cell);
  for (std::size_t a = 0; a < values.size(); ++a) params[plan.spec.axes[a].key] = values[a];
  rj["parameters"] = params;
  rj["shard"] = shard_text;
  rj["time_limit_s"] = time_limit_s;

  auto overrides = plan.run_overrides(index);
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&]() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const bool perturbed = plan.spec.perturb_pose_sigma_m > 0 || plan.spec.perturb_heading_sigma_rad > 0;
  RunSummary summary;
  worlds::Scenario s;
  bool loaded = false;
  ControllerSetup setup;
  std::string setup_error;
  try {
    s = worlds::load_scenario_text(plan.scenario_text, plan.scenario_file, overrides);
    loaded = true;
    if (perturbed) {
      const auto offsets = pose_perturbation(r.seed, s.robots.size(), plan.spec.perturb_pose_sigma_m,
                                             plan.spec.perturb_heading_sigma_rad);
      nlohmann::json pj = nlohmann::json::array();
      for (std::size_t i = 0; i < offsets.size(); ++i) {
        pj.push_back({{"robot", i + 1},
                      {"dx_m", offsets[i].dx_m},
                      {"dy_m", offsets[i].dy_m},
                      {"dtheta_rad", offsets[i].dtheta_rad}});
      }
      rj["perturbation"] = pj;
      const auto extra =
          perturbation_overrides(s, offsets, plan.spec.perturb_pose_sigma_m, plan.spec.perturb_heading_sigma_rad);
      overrides.insert(overrides.end(), extra.begin(), extra.end());
      worlds::Scenario unperturbed = std::move(s);
      try {
        s = worlds::load_scenario_text(plan.scenario_text, plan.scenario_file, overrides);
      } catch (const worlds::ScenarioError&) {
        // The loader refuses the start (a chassis outside the arena, on another, ...): keep the
        // infeasible start for inspection, the scenario with the perturbed poses.
        s = std::move(unperturbed);
        for (std::size_t i = 0; i < s.robots.size() && i < offsets.size(); ++i) {
          auto& p = s.robots[i].initial;
          if (plan.spec.perturb_pose_sigma_m > 0) {
            p.x_m += offsets[i].dx_m;
            p.y_m += offsets[i].dy_m;
          }
          if (plan.spec.perturb_heading_sigma_rad > 0) p.theta_rad += offsets[i].dtheta_rad;
        }
        throw;
      }
    }
    setup = build_controller(s);
  } catch (const std::exception& e) {
    setup_error = std::string(perturbed ? "setup failed (perturbed start): " : "setup failed: ") + e.what();
    while (!setup_error.empty() && setup_error.back() == '\n') setup_error.pop_back();
  }
  nlohmann::json ov = nlohmann::json::array();
  for (const auto& o : overrides) ov.push_back(o.key_path + "=" + o.value);
  rj["overrides"] = ov;

  if (!setup_error.empty()) {
    summary = setup_failure_summary(plan, r, loaded ? &s : nullptr, setup_error, elapsed());
    if (loaded) write_file_atomically(out_dir / "scenario.yaml", worlds::emit_scenario(s));
    write_file_atomically(out_dir / "summary.json", summary_text(summary));
  } else {
    RunRequest request;
    request.mode = plan.spec.mode;
    request.out = out_dir;
    request.force = true;         // the folder was just made, with its marker
    request.staged = false;       // runs/NNNNNN.tmp is the campaign's own staging folder
    request.check_setup = false;  // a setup Bullet refuses is a failed run, recorded in its folder
    request.settings.scenario_path = plan.scenario_file;
    request.settings.progress = false;
    request.settings.wall_time_limit_s = time_limit_s;
    request.settings.cancel = cancel;
    summary = std::move(run_pipeline(s, setup, request).run.summary);
  }
  write_file_atomically(out_dir / "run.json", rj.dump(2) + "\n");
  return summary;
}

CampaignRunReport run_campaign(const CampaignPlan& plan, const CampaignSettings& options) {
  CampaignRunReport report;
  const fs::path runs_dir = options.dir / "runs";
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < plan.run_count(); ++i) {
    if (!options.shard.contains(i)) continue;
    ++report.shard_runs;
    if (run_is_finished(plan, options.dir, i, options.retry_failed)) {
      ++report.already_done;
    } else {
      todo.push_back(i);
    }
  }
  CampaignProgress progress;
  progress.shard_runs = report.shard_runs;
  progress.already_done = report.already_done;
  progress.to_run = todo.size();
  if (options.on_progress) options.on_progress(progress);

  std::mutex mutex;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr first_error;
  const auto cancelled = [&]() { return options.cancel != nullptr && options.cancel->load(); };
  const std::string shard_text = options.shard.text();

  // One run: under its lock (another sweep into the same folder may be running it: then it is
  // left to that one, busy), in runs/NNNNNN.tmp, committed into runs/NNNNNN keeping a user's files.
  enum class Outcome { Done, Busy, Cancelled };
  const auto run_one = [&](std::size_t index) -> Outcome {
    const std::string name = run_dir_name(index, plan.run_count());
    const fs::path tmp = runs_dir / (name + ".tmp");
    const fs::path final_dir = runs_dir / name;
    common::FolderLock lock;
    try {
      lock = common::FolderLock(final_dir);
    } catch (const common::FolderBusy&) {
      return Outcome::Busy;
    }
    if (run_is_finished(plan, options.dir, index, options.retry_failed)) {
      std::lock_guard guard(mutex);
      ++report.already_done;
      return Outcome::Done;
    }
    std::error_code ec;
    if (fs::exists(fs::symlink_status(tmp, ec))) {
      if (!is_hybridnav_staging(tmp)) {
        throw RunFolderRefused(tmp.string() + " was not made by hybridnav (no " + std::string(kRunMarkerFile) +
                               "); move it away and resume");
      }
      fs::remove_all(tmp, ec);
      if (ec) throw common::OutputError("remove", tmp, ec.value());
    }
    if (fs::exists(fs::symlink_status(final_dir, ec))) check_run_directory(final_dir, true);
    try {
      const RunSummary summary =
          execute_planned_run(plan, index, tmp, options.time_limit_s, options.cancel, shard_text);
      if (cancelled()) {
        // Stopped from outside: not a result of the run. It runs again on resume.
        fs::remove_all(tmp, ec);
        std::lock_guard guard(mutex);
        ++report.abandoned;
        return Outcome::Cancelled;
      }
      if (!options.keep_trajectories) {
        fs::remove(tmp / "trajectory.csv", ec);
      }
      const std::vector<std::string> theirs =
          fs::exists(final_dir, ec) ? foreign_entries(final_dir) : std::vector<std::string>{};
      std::vector<std::string> replaced;
      commit_run_directory(tmp, final_dir, replaced, "run.json");
      const bool failed = !summary.ok();
      std::lock_guard guard(mutex);
      for (const auto& f : theirs) report.kept.push_back("runs/" + name + "/" + f);
      ++report.ran;
      if (failed) ++report.failed;
      progress.done = report.ran;
      progress.failed = report.failed;
      progress.last_index = index;
      progress.last_failed = failed;
      progress.last_error = failed ? summary.error.value_or(std::string()) : std::string();
      if (options.on_progress) options.on_progress(progress);
      return Outcome::Done;
    } catch (...) {
      std::error_code ignored;
      fs::remove_all(tmp, ignored);  // absent before this attempt, made under the lock: never half a run
      throw;
    }
  };

  std::vector<std::size_t> busy;
  const auto fail = [&](std::exception_ptr e) {
    std::lock_guard guard(mutex);
    if (!first_error) first_error = e;
    stop = true;
  };
  auto worker = [&]() {
    while (!stop.load() && !cancelled()) {
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size()) return;
      try {
        const Outcome o = run_one(todo[k]);
        if (o == Outcome::Cancelled) return;
        if (o == Outcome::Busy) {
          std::lock_guard guard(mutex);
          busy.push_back(todo[k]);
        }
      } catch (...) {
        fail(std::current_exception());
        return;
      }
    }
  };
  const unsigned threads = static_cast<unsigned>(
      std::max<std::size_t>(1, std::min<std::size_t>(options.threads == 0 ? 1 : options.threads, todo.size())));
  if (!todo.empty()) {
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
  }
  // The runs another process was running: wait for each, then take its result (or run it, when
  // that process stopped without finishing it).
  std::sort(busy.begin(), busy.end());
  for (std::size_t index : busy) {
    while (!stop.load() && !cancelled()) {
      try {
        if (run_one(index) != Outcome::Busy) break;
      } catch (...) {
        fail(std::current_exception());
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  if (first_error) std::rethrow_exception(first_error);
  report.complete = report.already_done + report.ran == report.shard_runs;
  return report;
}

bool run_succeeded(const RunSummary& summary) {
  if (!summary.ok() || !summary.converged || summary.collisions.value_or(1) != 0) return false;
  if (summary.physics &&
      (summary.physics->contacts_robot_robot != 0 || summary.physics->contacts_robot_obstacle != 0)) {
    return false;
  }
  return true;
}

}  // namespace hybridnav::engine
