// Running and merging campaigns in-process (kinematic mode, 3 s runs): shards and threads give the
// same campaign.csv, resuming skips finished runs, failed runs are recorded, merges refuse missing,
// duplicate and mismatched runs.

#include "engine/campaigns/campaign_merge.hpp"
#include "engine/campaigns/campaign_plan.hpp"
#include "engine/campaigns/campaign_runner.hpp"
#include "engine/run_folder.hpp"
#include "test_files.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace hybridnav::engine;
namespace fs = std::filesystem;

namespace {

using hybridnav::test::read_text;

std::string scenario_text() { return read_text(fs::path(HYBRIDNAV_SOURCE_DIR) / "scenarios/paper/example3.yaml"); }

struct TempDir {
  fs::path path;
  TempDir() {
    static int counter = 0;
    path = fs::temp_directory_path() /
           ("hybridnav-test-campaign-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

SweepSettings small_spec(std::uint64_t seed = 11) {
  SweepSettings s;
  s.axes = {{"snapshots.times_s", {"[]"}}, {"timing.duration_s", {"3"}}, {"controller.mu", {"0.01", "0.02"}}};
  s.runs_per_cell = 3;
  s.base_seed = seed;
  s.mode = RunMode::Kinematic;
  s.perturb_pose_sigma_m = 0.02;
  s.perturb_heading_sigma_rad = 0.05;
  return s;
}

CampaignPlan small_plan(std::uint64_t seed = 11) {
  return make_plan(scenario_text(), "example3.yaml", small_spec(seed));
}

CampaignRunReport run_into(const CampaignPlan& plan, const fs::path& dir, Shard shard, unsigned threads,
                           double time_limit_s = 0.0, bool retry_failed = false) {
  prepare_campaign_directory(plan, dir, false);
  CampaignSettings o;
  o.dir = dir;
  o.shard = shard;
  o.threads = threads;
  o.time_limit_s = time_limit_s;
  o.retry_failed = retry_failed;
  return run_campaign(plan, o);
}

std::vector<std::string> run_folders(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir / "runs")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A minimal CSV reader (quoted fields with doubled quotes).
std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field.push_back('"');
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field.push_back(c);
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(field);
      field.clear();
    } else if (c == '\n') {
      row.push_back(field);
      field.clear();
      rows.push_back(row);
      row.clear();
    } else {
      field.push_back(c);
    }
  }
  return rows;
}

std::string merge_error(const std::vector<fs::path>& dirs) {
  try {
    (void)collect_campaign(dirs);
  } catch (const CampaignMergeError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a campaign gives the same campaign.csv in one process and in shards and with threads", "[campaign]") {
  TempDir tmp;
  const CampaignPlan plan = small_plan();
  REQUIRE(plan.run_count() == 6);
  const auto full = run_into(plan, tmp.path / "full", {}, 2);
  CHECK(full.complete);
  CHECK(full.ran == 6);
  CHECK(full.already_done == 0);
  const auto s0 = run_into(plan, tmp.path / "s0", Shard{0, 2}, 1);
  const auto s1 = run_into(plan, tmp.path / "s1", Shard{1, 2}, 2);
  CHECK(s0.ran == 3);
  CHECK(s1.ran == 3);
  CHECK(s0.complete);
  CHECK(run_folders(tmp.path / "s0") == std::vector<std::string>{"000000", "000002", "000004"});
  CHECK(run_folders(tmp.path / "s1") == std::vector<std::string>{"000001", "000003", "000005"});

  const CampaignData a = collect_campaign({tmp.path / "full"});
  const CampaignData b = collect_campaign({tmp.path / "s1", tmp.path / "s0"});
  const std::string csv = campaign_csv(a);
  CHECK(csv == campaign_csv(b));
  CHECK(campaign_report(a, cell_statistics(a), {}) == campaign_report(b, cell_statistics(b), {}));

  // Seeds come from (base seed, index) only: the same in every folder, whichever shard or thread ran it.
  std::set<double> distances;
  for (std::size_t i = 0; i < 6; ++i) {
    const fs::path from_full = tmp.path / "full/runs" / run_dir_name(i, 6);
    const fs::path from_shard = tmp.path / (i % 2 == 0 ? "s0" : "s1") / "runs" / run_dir_name(i, 6);
    const auto rj = read_json_file(from_full / "run.json");
    const auto rs = read_json_file(from_shard / "run.json");
    CHECK(rj["seed"].get<std::uint64_t>() == campaign_run_seed(11, i));
    CHECK(rs["seed"].get<std::uint64_t>() == campaign_run_seed(11, i));
    CHECK(rj["plan_hash"] == plan.hash);
    CHECK(rs["shard"] == (i % 2 == 0 ? "0/2" : "1/2"));
    CHECK(rj["cell"].get<std::size_t>() == i / 3);
    const auto summary = read_json_file(from_full / "summary.json");
    CHECK(summary["seed"].get<std::uint64_t>() == campaign_run_seed(11, i));  // applied as seed=<value>
    CHECK(summary["status"] == "ok");
    distances.insert(summary["min_pair_distance_m"].get<double>());
    // The perturbed start was used: the run's resolved scenario has the perturbed pose.
    const double dx = rj["perturbation"][0]["dx_m"].get<double>();
    CHECK(dx != 0.0);
    CHECK_THAT(read_text(from_full / "scenario.yaml"),
               Catch::Contains("seed: " + std::to_string(campaign_run_seed(11, i))));
  }
  CHECK(distances.size() == 6);  // every run had its own perturbation

  // campaign.csv: a row per run, the swept keys, the success rule, no wall-clock column.
  const auto rows = parse_csv(csv);
  REQUIRE(rows.size() == 7);
  const auto& h = rows[0];
  const std::vector<std::string> head(h.begin(), h.begin() + 10);
  CHECK(head == std::vector<std::string>{"run", "cell", "replicate", "snapshots.times_s", "timing.duration_s",
                                         "controller.mu", "seed", "status", "error", "success"});
  for (const auto& col : h) CHECK(col.find("wall") == std::string::npos);
  CHECK(std::find(h.begin(), h.end(), "min_pair_distance_m") != h.end());
  CHECK(std::find(h.begin(), h.end(), "contacts_robot_robot") != h.end());
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
  };
  for (std::size_t i = 1; i < rows.size(); ++i) {
    REQUIRE(rows[i].size() == h.size());
    const auto summary = read_json_file(tmp.path / "full/runs" / run_dir_name(i - 1, 6) / "summary.json");
    CHECK(rows[i][col("run")] == std::to_string(i - 1));
    CHECK(rows[i][col("controller.mu")] == (i <= 3 ? "0.01" : "0.02"));
    CHECK(rows[i][col("seed")] == std::to_string(campaign_run_seed(11, i - 1)));
    const bool success = summary["status"] == "ok" && summary["converged"] == true && summary["collisions"] == 0;
    CHECK(rows[i][col("success")] == (success ? "true" : "false"));
    CHECK(std::stod(rows[i][col("min_pair_distance_m")]) == summary["min_pair_distance_m"].get<double>());
    CHECK(rows[i][col("contacts_robot_robot")].empty());  // kinematic: not applicable
  }
  const std::string timings = timings_csv(a);
  CHECK(timings.rfind("run,cell,status,sim_time_s,wall_time_s,real_time_factor\n", 0) == 0);
  CHECK(std::count(timings.begin(), timings.end(), '\n') == 7);
}

TEST_CASE("an interrupted campaign resumes: finished runs are skipped and unfinished ones rerun", "[campaign]") {
  TempDir tmp;
  const CampaignPlan plan = small_plan();
  const fs::path dir = tmp.path / "c";
  run_into(plan, dir, Shard{0, 2}, 1);
  const fs::path run0 = dir / "runs/000000/summary.json";
  const auto stamp = fs::last_write_time(run0);
  const std::string bytes0 = read_text(run0);
  // Leftovers of a killed process: a half-written run and a run folder of another plan.
  fs::create_directories(dir / "runs/000001.tmp");
  std::ofstream(dir / "runs/000001.tmp" / std::string(kRunMarkerFile)) << "made by hybridnav\n";  // written first
  std::ofstream(dir / "runs/000001.tmp/summary.json") << "{ half";
  fs::copy(dir / "runs/000002", dir / "runs/000003", fs::copy_options::recursive);
  {
    auto rj = read_json_file(dir / "runs/000003/run.json");
    rj["plan_hash"] = "0000000000000000";
    rj["index"] = 3;
    std::ofstream(dir / "runs/000003/run.json") << rj.dump();
  }
  CHECK(run_is_finished(plan, dir, 0));
  CHECK_FALSE(run_is_finished(plan, dir, 1));
  CHECK_FALSE(run_is_finished(plan, dir, 3));

  const auto r = run_into(plan, dir, {}, 2);
  CHECK(r.already_done == 3);
  CHECK(r.ran == 3);
  CHECK(r.complete);
  CHECK(fs::last_write_time(run0) == stamp);  // reused, not rerun
  CHECK(read_text(run0) == bytes0);
  CHECK(run_folders(dir) == std::vector<std::string>{"000000", "000001", "000002", "000003", "000004", "000005"});
  CHECK(read_json_file(dir / "runs/000003/run.json")["plan_hash"] == plan.hash);

  TempDir ref;
  run_into(plan, ref.path, {}, 1);
  CHECK(campaign_csv(collect_campaign({dir})) == campaign_csv(collect_campaign({ref.path})));

  const auto again = run_into(plan, dir, {}, 2);
  CHECK(again.already_done == 6);
  CHECK(again.ran == 0);
  CHECK(again.complete);
}

TEST_CASE("a cancelled campaign keeps its finished runs and discards the cancelled ones", "[campaign]") {
  TempDir tmp;
  const CampaignPlan plan = small_plan();
  prepare_campaign_directory(plan, tmp.path, false);
  std::atomic<bool> cancel{false};
  CampaignSettings o;
  o.dir = tmp.path;
  o.threads = 1;
  o.cancel = &cancel;
  o.on_progress = [&](const CampaignProgress& p) {
    if (p.done == 2) cancel = true;
  };
  const auto r = run_campaign(plan, o);
  CHECK_FALSE(r.complete);
  CHECK(r.ran == 2);
  CHECK(run_folders(tmp.path) == std::vector<std::string>{"000000", "000001"});
  cancel = false;
  o.on_progress = nullptr;
  const auto resumed = run_campaign(plan, o);
  CHECK(resumed.already_done == 2);
  CHECK(resumed.ran == 4);
  CHECK(resumed.complete);
}

TEST_CASE("failed runs are recorded with their reason and the campaign completes", "[campaign]") {
  TempDir tmp;
  SECTION("infeasible perturbed starts") {
    SweepSettings spec = small_spec();
    spec.perturb_pose_sigma_m = 5.0;  // robots land outside the workspace or on top of each other
    const CampaignPlan plan = make_plan(scenario_text(), "example3.yaml", spec);
    const auto r = run_into(plan, tmp.path, {}, 2);
    CHECK(r.complete);
    CHECK(r.ran == 6);
    CHECK(r.failed == 6);
    const CampaignData data = collect_campaign({tmp.path});
    for (const auto& rec : data.runs) {
      CHECK(rec.summary.status == RunStatus::Failed);
      CHECK(rec.summary.failure_stage == "setup");
      CHECK_THAT(rec.summary.error.value_or(""), Catch::StartsWith("setup failed (perturbed start): "));
      // Located in the file, or (a chassis outside the arena, refused by the loader) at the
      // perturbation's override of the robot's position.
      CHECK_THAT(rec.summary.error.value_or(""), Catch::Contains("example3.yaml") || Catch::Contains("--set 'robots["));
      CHECK_FALSE(rec.summary.min_pair_distance_m.has_value());
      CHECK_FALSE(rec.summary.collisions.has_value());
      CHECK(fs::exists(rec.dir / "scenario.yaml"));  // the infeasible start, for inspection
    }
    const auto stats = cell_statistics(data);
    CHECK(stats[0].failed == 3);
    CHECK(stats[0].successes == 0);
    CHECK(stats[0].min_pair_distance_m.n == 0);
    const std::string report = campaign_report(data, stats, {});
    CHECK_THAT(report, Catch::Contains("Failures:"));
    CHECK_THAT(report, Catch::Contains("setup failed (perturbed start)"));
  }
  SECTION("a wall-clock time limit, then --retry-failed") {
    const CampaignPlan plan = small_plan();
    const auto r = run_into(plan, tmp.path, {}, 2, 1e-9);
    CHECK(r.complete);
    CHECK(r.failed == 6);
    const CampaignData data = collect_campaign({tmp.path});
    for (const auto& rec : data.runs) CHECK_THAT(rec.summary.error.value_or(""), Catch::Contains("time limit"));
    // Without --retry-failed the failed runs count as finished; with it they run again.
    CHECK(run_into(plan, tmp.path, {}, 2).ran == 0);
    const auto retried = run_into(plan, tmp.path, {}, 2, 0.0, true);
    CHECK(retried.ran == 6);
    CHECK(retried.failed == 0);
  }
}

TEST_CASE("merging refuses missing or duplicate or mismatched runs and names them", "[campaign]") {
  TempDir tmp;
  const CampaignPlan plan = small_plan();
  run_into(plan, tmp.path / "s0", Shard{0, 2}, 2);
  run_into(plan, tmp.path / "s1", Shard{1, 2}, 2);
  CHECK(merge_error({tmp.path / "s0", tmp.path / "s1"}).empty());

  std::string e = merge_error({tmp.path / "s0"});
  CHECK_THAT(e, Catch::Contains("3 of 6 planned runs are missing: 1, 3, 5"));
  CHECK_THAT(e, Catch::Contains("shard 1/2"));

  fs::copy(tmp.path / "s0", tmp.path / "s0-copy", fs::copy_options::recursive);
  e = merge_error({tmp.path / "s0", tmp.path / "s1", tmp.path / "s0-copy"});
  CHECK_THAT(e, Catch::Contains("3 run(s) are present more than once"));
  CHECK_THAT(e, Catch::Contains("run 2 is in " + (tmp.path / "s0/runs/000002").string() + " and " +
                                (tmp.path / "s0-copy/runs/000002").string()));

  e = merge_error({tmp.path / "s0", tmp.path / "s0", tmp.path / "s1"});
  CHECK_THAT(e, Catch::Contains("given more than once"));

  const CampaignPlan other = small_plan(12);
  run_into(other, tmp.path / "other", Shard{1, 2}, 2);
  e = merge_error({tmp.path / "s0", tmp.path / "other"});
  CHECK_THAT(e, Catch::Contains("different campaigns"));
  CHECK_THAT(e, Catch::Contains(plan.hash));
  CHECK_THAT(e, Catch::Contains(other.hash));
  CHECK_THAT(e, Catch::Contains((tmp.path / "other").string()));

  // A run folder of the other campaign slipped into a shard.
  fs::copy(tmp.path / "other/runs/000001", tmp.path / "s0-copy/runs/000001", fs::copy_options::recursive);
  e = merge_error({tmp.path / "s0-copy"});
  CHECK_THAT(e, Catch::Contains((tmp.path / "s0-copy/runs/000001").string() + ": belongs to another campaign"));

  fs::create_directories(tmp.path / "empty");
  e = merge_error({tmp.path / "s0", tmp.path / "empty"});
  CHECK_THAT(e, Catch::Contains("has no plan.json"));

  // An edited plan no longer matches its scenario.
  auto pj = read_json_file(tmp.path / "s1/plan.json");
  pj["runs_per_cell"] = 4;
  std::ofstream(tmp.path / "s1/plan.json") << pj.dump();
  e = merge_error({tmp.path / "s0", tmp.path / "s1"});
  CHECK_THAT(e, Catch::Contains("does not match"));
}

TEST_CASE("a campaign folder of another plan is refused unless --force", "[campaign]") {
  TempDir tmp;
  const CampaignPlan a = small_plan(11);
  const CampaignPlan b = small_plan(12);
  run_into(a, tmp.path / "c", Shard{0, 3}, 1);
  prepare_campaign_directory(a, tmp.path / "c", false);  // the same plan: resume
  try {
    prepare_campaign_directory(b, tmp.path / "c", false);
    FAIL("another campaign was accepted");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(e.what(), Catch::Contains("holds another campaign"));
    CHECK_THAT(e.what(), Catch::Contains(a.hash));
    CHECK_THAT(e.what(), Catch::Contains("--force"));
  }
  prepare_campaign_directory(b, tmp.path / "c", true);
  CHECK(fs::is_empty(tmp.path / "c/runs"));
  CHECK(read_json_file(tmp.path / "c/plan.json")["plan_hash"] == b.hash);

  fs::create_directories(tmp.path / "user");
  std::ofstream(tmp.path / "user/notes.txt") << "mine";
  CHECK_THROWS_WITH(prepare_campaign_directory(a, tmp.path / "user", false), Catch::Contains("not empty"));
  prepare_campaign_directory(a, tmp.path / "user", true);
  CHECK(fs::exists(tmp.path / "user/notes.txt"));
}

TEST_CASE("cell statistics and report.md follow the runs", "[campaign]") {
  TempDir tmp;
  SweepSettings spec = small_spec();
  spec.axes = {{"snapshots.times_s", {"[]"}},
               {"timing.duration_s", {"20"}},
               {"timing.convergence_tolerance_m", {"0.005", "0.3"}}};
  spec.runs_per_cell = 4;
  const CampaignPlan plan = make_plan(scenario_text(), "example3.yaml", spec);
  run_into(plan, tmp.path, {}, 2);
  const CampaignData data = collect_campaign({tmp.path});
  const auto stats = cell_statistics(data);
  REQUIRE(stats.size() == 2);
  for (std::size_t c = 0; c < 2; ++c) {
    std::size_t successes = 0;
    std::vector<double> d, t;
    for (std::size_t k = 0; k < 4; ++k) {
      const auto j = read_json_file(tmp.path / "runs" / run_dir_name(c * 4 + k, 8) / "summary.json");
      if (j["status"] == "ok" && j["converged"] == true && j["collisions"] == 0) ++successes;
      d.push_back(j["min_pair_distance_m"].get<double>());
      if (!j["time_to_converge_s"].is_null()) t.push_back(j["time_to_converge_s"].get<double>());
    }
    std::sort(d.begin(), d.end());
    CHECK(stats[c].runs == 4);
    CHECK(stats[c].successes == successes);
    CHECK(stats[c].success_rate == Approx(successes / 4.0));
    CHECK(stats[c].wilson_low <= stats[c].success_rate);
    CHECK(stats[c].wilson_high >= stats[c].success_rate);
    CHECK(stats[c].min_pair_distance_m.n == 4);
    CHECK(stats[c].min_pair_distance_m.min == d.front());
    CHECK(stats[c].min_pair_distance_m.max == d.back());
    CHECK(stats[c].min_pair_distance_m.median == Approx((d[1] + d[2]) / 2));
    CHECK(stats[c].min_pair_distance_m.p10 == Approx(d[0] + 0.3 * (d[1] - d[0])));
    CHECK(stats[c].time_to_converge_s.n == t.size());
  }
  // The loose tolerance converges where the strict one does not (example3 in 20 s).
  CHECK(stats[1].successes > stats[0].successes);

  const std::string report = campaign_report(data, stats, {{"Success", "success_rate.png"}});
  CHECK_THAT(report, Catch::Contains(plan.hash));
  CHECK_THAT(report, Catch::Contains("## Cell 0: snapshots.times_s = [], timing.duration_s = 20, "
                                     "timing.convergence_tolerance_m = 0.005"));
  CHECK_THAT(report, Catch::Contains("## Cell 1:"));
  std::size_t tables = 0;
  for (std::size_t p = report.find("| metric | n | min | 10 % | median | 90 % | max |"); p != std::string::npos;
       p = report.find("| metric | n | min | 10 % | median | 90 % | max |", p + 1)) {
    ++tables;
  }
  CHECK(tables == 2);
  CHECK_THAT(report, Catch::Contains("![Success](success_rate.png)"));

  const auto cells = parse_csv(cells_csv(data, stats));
  REQUIRE(cells.size() == 3);
  CHECK(cells[0][0] == "cell");
  CHECK(cells[2][3] == "0.3");
  CHECK(cells[2][4] == "4");
  CHECK(cells[2][5] == std::to_string(stats[1].successes));

  // Plot data: the success rate against the swept tolerance, one series.
  const int axis = success_plot_axis(plan, "");
  CHECK(axis == 2);
  const auto sp = success_plot_data(data, stats, axis);
  REQUIRE(sp.series.size() == 1);
  CHECK(sp.series[0].x == std::vector<double>{0.005, 0.3});
  CHECK(sp.series[0].rate == std::vector<double>{stats[0].success_rate, stats[1].success_rate});
  CHECK_THROWS_AS(success_plot_axis(plan, "noise.pose_sigma_m"), std::invalid_argument);
  const auto md = min_distance_samples(data);
  REQUIRE(md.size() == 2);
  CHECK(md[0].label == "0.005");
  CHECK(md[1].values.size() == 4);
}
