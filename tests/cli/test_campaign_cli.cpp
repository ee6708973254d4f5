// `hybridnav sweep` and `hybridnav merge` through the built executable (HYBRIDNAV_BINARY), in
// kinematic mode with tiny grids and short runs: shards, threads, GNU parallel, a SIGKILLed and
// resumed campaign, refused merges, failed runs and the plots.

#include "engine/campaigns/campaign_merge.hpp"
#include "engine/campaigns/campaign_plan.hpp"
#include "engine/campaigns/campaign_runner.hpp"
#include "pictures/campaign_plots.hpp"
#include "render/png_file.hpp"
#include "test_files.hpp"

#include <catch2/catch.hpp>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace fs = std::filesystem;

namespace {

using hybridnav::test::read_text;

// Sweeps in these tests must not pick up the shard of a Slurm job the tests happen to run in.
void clear_slurm_environment() {
  for (const char* v : {"SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_MIN", "SLURM_ARRAY_TASK_MAX",
                        "SLURM_ARRAY_TASK_STEP"}) {
    ::unsetenv(v);
  }
}

struct TempDir {
  fs::path path;
  TempDir() {
    static int counter = 0;
    clear_slurm_environment();
    path = fs::temp_directory_path() /
           ("hybridnav-test-campaign-cli-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

struct Result {
  int code{-1};
  std::string err;
};

// Runs `hybridnav ARGS` through the shell (ARGS is shell text), capturing stderr.
Result run_hybridnav(const std::string& args, const fs::path& tmp, const std::string& env_prefix = "") {
  const fs::path err = tmp / "stderr.txt";
  const std::string cmd = env_prefix + "'" HYBRIDNAV_BINARY "' " + args + " >/dev/null 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = read_text(err);
  return r;
}

std::string scenario() {
  return "'" + (fs::path(HYBRIDNAV_SOURCE_DIR) / "scenarios/paper/example3.yaml").string() + "'";
}

// 2 cells x 3 runs of 3 s, perturbed starts so that every run differs.
std::string small_sweep() {
  return "sweep " + scenario() +
         " --mode kinematic --set 'snapshots.times_s=[]' --set timing.duration_s=3 --set controller.mu=0.01,0.02"
         " --perturb-poses 0.02 --perturb-heading 0.05 --runs 3 --seed 5 --quiet";
}

std::size_t count_lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

std::vector<std::string> committed_runs(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir / "runs", ec)) {
    const std::string n = e.path().filename().string();
    if (n.find('.') == std::string::npos) names.push_back(n);
  }
  std::sort(names.begin(), names.end());
  return names;
}

bool gnu_parallel_available(const fs::path& tmp) {
  const fs::path out = tmp / "parallel-version.txt";
  const std::string cmd = "parallel --version >'" + out.string() + "' 2>/dev/null";
  if (std::system(cmd.c_str()) != 0) return false;
  return read_text(out).find("GNU parallel") != std::string::npos;
}

std::size_t non_white_pixels(const hybridnav::render::Image& img) {
  std::size_t n = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const auto* p = img.pixel(x, y);
      if (p[0] < 250 || p[1] < 250 || p[2] < 250) ++n;
    }
  }
  return n;
}

void check_png(const fs::path& path, int width, int height) {
  INFO(path.string());
  REQUIRE(fs::exists(path));
  const std::string bytes = read_text(path);
  REQUIRE(bytes.size() > 8);
  CHECK(bytes.substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
  const auto img = hybridnav::render::read_png(path.string());
  CHECK(img.width == width);
  CHECK(img.height == height);
  // Axes, ticks, labels and data: a real picture, not a blank canvas.
  CHECK(non_white_pixels(img) > static_cast<std::size_t>(width * height / 100));
}

}  // namespace

TEST_CASE("sweep: one process gives the same campaign.csv as two merged shards", "[campaign][cli]") {
  TempDir tmp;
  const fs::path one = tmp.path / "one", s0 = tmp.path / "s0", s1 = tmp.path / "s1";
  auto r = run_hybridnav(small_sweep() + " -j 2 --out " + one.string(), tmp.path);
  REQUIRE(r.code == 0);
  for (const char* f : {"plan.json", "scenario.yaml", "campaign.csv", "cells.csv", "timings.csv", "report.md",
                        "success_rate.png", "min_distance.png"}) {
    CHECK(fs::exists(one / f));
  }
  CHECK(committed_runs(one).size() == 6);
  r = run_hybridnav(small_sweep() + " -j 1 --shard 0/2 --out " + s0.string(), tmp.path);
  REQUIRE(r.code == 0);
  r = run_hybridnav(small_sweep() + " -j 2 --shard 1/2 --out " + s1.string(), tmp.path);
  REQUIRE(r.code == 0);
  CHECK(committed_runs(s0) == std::vector<std::string>{"000000", "000002", "000004"});
  CHECK(committed_runs(s1) == std::vector<std::string>{"000001", "000003", "000005"});
  CHECK_FALSE(fs::exists(s0 / "campaign.csv"));  // a shard does not merge itself
  // Merge into the first folder (the default --out).
  r = run_hybridnav("merge " + s0.string() + " " + s1.string(), tmp.path);
  REQUIRE(r.code == 0);
  const std::string csv = read_text(one / "campaign.csv");
  CHECK(count_lines(csv) == 7);
  CHECK(read_text(s0 / "campaign.csv") == csv);
  CHECK(read_text(s0 / "report.md") == read_text(one / "report.md"));
  CHECK(read_text(s0 / "cells.csv") == read_text(one / "cells.csv"));
  // The seeds in the table are the runs' own, derived from (--seed, index) whatever the shard.
  for (std::size_t i = 0; i < 6; ++i) {
    const std::string seed = std::to_string(hybridnav::engine::campaign_run_seed(5, i));
    CHECK_THAT(csv, Catch::Contains("\n" + std::to_string(i) + "," + std::to_string(i / 3) + "," +
                                    std::to_string(i % 3) + ",[],3," + (i < 3 ? "0.01," : "0.02,") + seed + ",ok,"));
  }
}

TEST_CASE("sweep: -j 1 gives the same campaign.csv as -j 2", "[campaign][cli]") {
  TempDir tmp;
  REQUIRE(run_hybridnav(small_sweep() + " -j 1 --out " + (tmp.path / "j1").string(), tmp.path).code == 0);
  REQUIRE(run_hybridnav(small_sweep() + " -j 2 --out " + (tmp.path / "j2").string(), tmp.path).code == 0);
  const std::string a = read_text(tmp.path / "j1/campaign.csv");
  CHECK(count_lines(a) == 7);
  CHECK(a == read_text(tmp.path / "j2/campaign.csv"));
  CHECK(read_text(tmp.path / "j1/report.md") == read_text(tmp.path / "j2/report.md"));
  // Wall times are only in timings.csv.
  CHECK(a.find("wall") == std::string::npos);
  CHECK_THAT(read_text(tmp.path / "j1/timings.csv"), Catch::StartsWith("run,cell,status,sim_time_s,wall_time_s"));
}

TEST_CASE("sweep: a campaign killed midway resumes and reuses its finished runs and ends the same", "[campaign][cli]") {
  TempDir tmp;
  // Slower runs (fixed-step RK4) so that the kill lands in the middle: 10 runs of ~0.3 s, one thread.
  const std::vector<std::string> args = {HYBRIDNAV_BINARY,
                                         "sweep",
                                         (fs::path(HYBRIDNAV_SOURCE_DIR) / "scenarios/paper/example3.yaml").string(),
                                         "--mode",
                                         "kinematic",
                                         "--set",
                                         "snapshots.times_s=[]",
                                         "--set",
                                         "timing.duration_s=5",
                                         "--set",
                                         "kinematic.integrator=fixed_step",
                                         "--perturb-poses",
                                         "0.02",
                                         "--runs",
                                         "10",
                                         "--seed",
                                         "9",
                                         "--quiet"};
  auto shell_args = [&](const fs::path& out, const std::string& jobs) {
    std::string s;
    for (std::size_t i = 1; i < args.size(); ++i) s += "'" + args[i] + "' ";
    return s + "-j " + jobs + " --out " + out.string();
  };
  const fs::path dir = tmp.path / "killed";
  std::vector<std::string> argv_s = args;
  for (const char* extra : {"-j", "1", "--out"}) argv_s.emplace_back(extra);
  argv_s.push_back(dir.string());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  REQUIRE(posix_spawn(&pid, HYBRIDNAV_BINARY, &actions, nullptr, argv.data(), environ) == 0);
  posix_spawn_file_actions_destroy(&actions);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (committed_runs(dir).size() < 2 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  REQUIRE(WIFSIGNALED(status));
  const auto finished = committed_runs(dir);
  INFO("runs finished before the kill: " << finished.size());
  REQUIRE(finished.size() >= 2);
  REQUIRE(finished.size() < 10);  // killed midway
  CHECK_FALSE(fs::exists(dir / "campaign.csv"));
  std::map<std::string, fs::file_time_type> stamps;
  for (const auto& n : finished) stamps[n] = fs::last_write_time(dir / "runs" / n / "summary.json");

  // Resume with the same command (here with two threads), not quiet: it reports the skipped runs.
  std::string resume = shell_args(dir, "2");
  resume.erase(resume.find("'--quiet' "), 10);
  const Result r = run_hybridnav(resume, tmp.path);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.err, Catch::Contains("(" + std::to_string(finished.size()) + " finished before: skipped)"));
  CHECK(committed_runs(dir).size() == 10);
  for (const auto& [n, t] : stamps) {
    INFO(n);
    CHECK(fs::last_write_time(dir / "runs" / n / "summary.json") == t);  // reused, not rerun
  }
  REQUIRE(run_hybridnav(shell_args(tmp.path / "straight", "2"), tmp.path).code == 0);
  const std::string csv = read_text(dir / "campaign.csv");
  CHECK(count_lines(csv) == 11);
  CHECK(csv == read_text(tmp.path / "straight/campaign.csv"));
}

TEST_CASE("merge refuses missing or duplicate or mismatched shards with clear messages", "[campaign][cli]") {
  TempDir tmp;
  const fs::path s0 = tmp.path / "s0", s1 = tmp.path / "s1", s2 = tmp.path / "s2", other = tmp.path / "other";
  for (int i = 0; i < 3; ++i) {
    const fs::path d = tmp.path / ("s" + std::to_string(i));
    REQUIRE(
        run_hybridnav(small_sweep() + " -j 2 --shard " + std::to_string(i) + "/3 --out " + d.string(), tmp.path).code ==
        0);
  }
  // Another campaign: another --seed.
  std::string other_sweep = small_sweep();
  other_sweep.replace(other_sweep.find("--seed 5"), 8, "--seed 6");
  REQUIRE(run_hybridnav(other_sweep + " --shard 2/3 --out " + other.string(), tmp.path).code == 0);
  const std::string hash = hybridnav::engine::read_json_file(s0 / "plan.json")["plan_hash"];
  const std::string other_hash = hybridnav::engine::read_json_file(other / "plan.json")["plan_hash"];
  REQUIRE(hash != other_hash);

  Result r =
      run_hybridnav("merge " + s0.string() + " " + s1.string() + " --out " + (tmp.path / "m").string(), tmp.path);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("2 of 6 planned runs are missing: 2, 5 (all runs of shard 2/3)"));
  CHECK_FALSE(fs::exists(tmp.path / "m/campaign.csv"));

  r = run_hybridnav("merge " + s0.string() + " " + s1.string() + " " + s2.string() + " " + s1.string(), tmp.path);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains(s1.string() + " is given more than once"));

  fs::copy(s1, tmp.path / "s1-again", fs::copy_options::recursive);
  r = run_hybridnav(
      "merge " + s0.string() + " " + s1.string() + " " + s2.string() + " " + (tmp.path / "s1-again").string(),
      tmp.path);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("2 run(s) are present more than once"));
  CHECK_THAT(r.err, Catch::Contains("run 1 is in " + (s1 / "runs/000001").string() + " and " +
                                    (tmp.path / "s1-again/runs/000001").string()));
  CHECK_THAT(r.err, Catch::Contains("run 4 is in"));

  r = run_hybridnav("merge " + s0.string() + " " + s1.string() + " " + other.string(), tmp.path);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("different campaigns"));
  CHECK_THAT(r.err, Catch::Contains(s0.string() + ": plan hash " + hash));
  CHECK_THAT(r.err, Catch::Contains(other.string() + ": plan hash " + other_hash));

  r = run_hybridnav("merge " + s0.string() + " " + tmp.path.string(), tmp.path);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains(tmp.path.string() + " has no plan.json"));

  r = run_hybridnav("merge " + s0.string() + " " + s1.string() + " " + s2.string() + " --plot-x no.such.key --out " +
                        (tmp.path / "m").string(),
                    tmp.path);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("--plot-x no.such.key is not a swept key"));

  r = run_hybridnav(
      "merge " + s0.string() + " " + s1.string() + " " + s2.string() + " --out " + (tmp.path / "m").string(), tmp.path);
  CHECK(r.code == 0);
  CHECK(count_lines(read_text(tmp.path / "m/campaign.csv")) == 7);
}

TEST_CASE("sweep refuses bad input with clear messages and takes its shard from Slurm", "[campaign][cli]") {
  TempDir tmp;
  const std::string out = " --out " + (tmp.path / "c").string();
  Result r = run_hybridnav(small_sweep() + " --shard 3/3" + out, tmp.path);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("--shard '3/3'"));
  r = run_hybridnav(small_sweep() + " --set seed=1,2" + out, tmp.path);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("--runs"));
  r = run_hybridnav(small_sweep() + " --set controller.mu=0.5,0.7" + out, tmp.path);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("given twice"));
  r = run_hybridnav(small_sweep() + " --set noise.no_such_key=1,2" + out, tmp.path);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("no_such_key"));
  r = run_hybridnav(small_sweep() + " --set ground.wheel_friction=1,-1" + out, tmp.path);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("with --set ground.wheel_friction=-1"));
  CHECK_FALSE(fs::exists(tmp.path / "c"));  // nothing was written

  // A Slurm array task: the shard comes from its environment (array 4-5: task 5 is shard 1/2).
  r = run_hybridnav(small_sweep() + out, tmp.path,
                    "SLURM_ARRAY_TASK_ID=5 SLURM_ARRAY_TASK_MIN=4 SLURM_ARRAY_TASK_MAX=5 SLURM_ARRAY_TASK_COUNT=2 ");
  REQUIRE(r.code == 0);
  CHECK(committed_runs(tmp.path / "c") == std::vector<std::string>{"000001", "000003", "000005"});
  CHECK(hybridnav::engine::read_json_file(tmp.path / "c/runs/000003/run.json")["shard"] == "1/2");
  CHECK_FALSE(fs::exists(tmp.path / "c/campaign.csv"));
  r = run_hybridnav(small_sweep() + out, tmp.path, "SLURM_ARRAY_TASK_ID=7 SLURM_ARRAY_TASK_COUNT=2 ");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("not a contiguous range"));
  r = run_hybridnav(small_sweep() + out, tmp.path, "SLURM_ARRAY_TASK_ID=1 ");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("SLURM_ARRAY_TASK_COUNT"));

  // The folder now holds this campaign: another one is refused.
  std::string other = small_sweep();
  other.replace(other.find("--runs 3"), 8, "--runs 2");
  r = run_hybridnav(other + out, tmp.path);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("holds another campaign"));
}

TEST_CASE("shards run by GNU parallel merge to the same campaign.csv", "[campaign][cli]") {
  TempDir tmp;
  if (!gnu_parallel_available(tmp.path)) {
    WARN("GNU parallel is not on PATH: skipping the parallel test (apt-get install parallel)");
    return;
  }
  REQUIRE(run_hybridnav(small_sweep() + " -j 2 --out " + (tmp.path / "one").string(), tmp.path).code == 0);
  const std::string cmd = "parallel --will-cite -j 3 \"'" HYBRIDNAV_BINARY "' " + small_sweep() +
                          " -j 1 --shard {}/3 --out '" + tmp.path.string() + "/shard-{}'\" ::: 0 1 2 2>'" +
                          (tmp.path / "parallel.txt").string() + "'";
  const int status = std::system(cmd.c_str());
  INFO(read_text(tmp.path / "parallel.txt"));
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  for (int i = 0; i < 3; ++i) CHECK(committed_runs(tmp.path / ("shard-" + std::to_string(i))).size() == 2);
  const Result r = run_hybridnav("merge " + (tmp.path / "shard-0").string() + " " + (tmp.path / "shard-1").string() +
                                     " " + (tmp.path / "shard-2").string() + " --out " + (tmp.path / "merged").string(),
                                 tmp.path);
  REQUIRE(r.code == 0);
  CHECK(read_text(tmp.path / "merged/campaign.csv") == read_text(tmp.path / "one/campaign.csv"));
  CHECK(read_text(tmp.path / "merged/report.md") == read_text(tmp.path / "one/report.md"));
}

TEST_CASE("failed runs are recorded with their reason and the sweep completes", "[campaign][cli]") {
  TempDir tmp;
  // Robot 1 at x = -1.42 is beyond the wall x = -1.4 (its chassis still inside the arena, which the
  // loader checks): that cell's controller cannot be built.
  Result r = run_hybridnav("sweep " + scenario() +
                               " --mode kinematic --set 'snapshots.times_s=[]' --set timing.duration_s=3"
                               " --set 'robots[1].x_m=-1.0,-1.42' --runs 2 --seed 1 --quiet --out " +
                               (tmp.path / "grid").string(),
                           tmp.path);
  REQUIRE(r.code == 0);
  std::string csv = read_text(tmp.path / "grid/campaign.csv");
  REQUIRE(count_lines(csv) == 5);
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);  // header
  for (int i = 0; i < 4; ++i) {
    std::getline(lines, line);
    if (i < 2) {
      CHECK_THAT(line, Catch::Contains(",-1.0,") && Catch::Contains(",ok,,"));
    } else {
      CHECK_THAT(line, Catch::Contains(",-1.42,") && Catch::Contains(",failed,") &&
                           Catch::Contains("setup failed: example3.yaml:") && Catch::Contains(",false,"));
    }
  }
  const std::string report = read_text(tmp.path / "grid/report.md");
  CHECK_THAT(report, Catch::Contains("Failures:"));
  CHECK_THAT(report, Catch::Contains("- 2 x setup failed: example3.yaml:"));

  // A time limit no run can meet: every run fails with the reason, and the campaign still ends.
  r = run_hybridnav(small_sweep() + " --time-limit 0.000000001 --out " + (tmp.path / "slow").string(), tmp.path);
  REQUIRE(r.code == 0);
  csv = read_text(tmp.path / "slow/campaign.csv");
  CHECK(count_lines(csv) == 7);
  std::size_t failed = 0;
  for (std::size_t p = csv.find(",failed,time limit of"); p != std::string::npos;
       p = csv.find(",failed,time limit of", p + 1)) {
    ++failed;
  }
  CHECK(failed == 6);

  // Huge perturbations: the starts are infeasible.
  std::string big = small_sweep();
  big.replace(big.find("--perturb-poses 0.02"), 20, "--perturb-poses 5");
  r = run_hybridnav(big + " --out " + (tmp.path / "big").string(), tmp.path);
  REQUIRE(r.code == 0);
  csv = read_text(tmp.path / "big/campaign.csv");
  CHECK(count_lines(csv) == 7);
  failed = 0;
  // Located in the file, or at the perturbation's override when the loader refuses the start.
  for (const std::string reason :
       {"setup failed (perturbed start): example3.yaml:", "setup failed (perturbed start): --set 'robots["}) {
    for (std::size_t p = csv.find(reason); p != std::string::npos; p = csv.find(reason, p + 1)) ++failed;
  }
  CHECK(failed == 6);
  failed = 0;
  for (std::size_t p = csv.find(",failed,"); p != std::string::npos; p = csv.find(",failed,", p + 1)) ++failed;
  CHECK(failed == 6);
}

TEST_CASE("the campaign plots are valid PNGs of the expected size", "[campaign][cli]") {
  TempDir tmp;
  const fs::path one = tmp.path / "one";
  REQUIRE(run_hybridnav(small_sweep() + " --out " + one.string(), tmp.path).code == 0);
  check_png(one / "success_rate.png", 960, 600);
  check_png(one / "min_distance.png", 960, 600);
  CHECK_THAT(read_text(one / "report.md"),
             Catch::Contains("](success_rate.png)") && Catch::Contains("](min_distance.png)"));

  const fs::path m = tmp.path / "small";
  REQUIRE(run_hybridnav("merge " + one.string() + " --plot-size 640x400 --out " + m.string(), tmp.path).code == 0);
  check_png(m / "success_rate.png", 640, 400);
  check_png(m / "min_distance.png", 640, 400);
  CHECK(read_text(m / "campaign.csv") == read_text(one / "campaign.csv"));

  REQUIRE(run_hybridnav("merge " + one.string() + " --no-plots --out " + (tmp.path / "none").string(), tmp.path).code ==
          0);
  CHECK_FALSE(fs::exists(tmp.path / "none/success_rate.png"));
  CHECK(fs::exists(tmp.path / "none/report.md"));
  CHECK(run_hybridnav("merge " + one.string() + " --plot-size 12x5", tmp.path).code == 2);

  // The glue in-process: two series (one per controller.mu) against the swept noise key.
  hybridnav::engine::SweepSettings spec;
  spec.axes = {{"snapshots.times_s", {"[]"}},
               {"timing.duration_s", {"3"}},
               {"controller.mu", {"0.01", "0.02"}},
               {"noise.pose_sigma_m", {"0", "0.01", "0.02"}}};
  spec.runs_per_cell = 1;
  spec.mode = hybridnav::engine::RunMode::Kinematic;
  const auto plan = hybridnav::engine::make_plan(
      read_text(fs::path(HYBRIDNAV_SOURCE_DIR) / "scenarios/paper/example3.yaml"), "example3.yaml", spec);
  CHECK(hybridnav::engine::success_plot_axis(plan, "") == 3);  // the noise key, though not the first
  const fs::path g = tmp.path / "glue";
  REQUIRE(
      run_hybridnav("sweep " + scenario() +
                        " --mode kinematic --set 'snapshots.times_s=[]' --set timing.duration_s=3"
                        " --set controller.mu=0.01,0.02 --set noise.pose_sigma_m=0,0.01,0.02 --runs 1 --seed 1 --quiet"
                        " --no-plots --out " +
                        g.string(),
                    tmp.path)
          .code == 0);
  const auto data = hybridnav::engine::collect_campaign({g});
  const auto stats = hybridnav::engine::cell_statistics(data);
  const auto sp = hybridnav::engine::success_plot_data(data, stats, 3);
  REQUIRE(sp.series.size() == 2);
  CHECK(sp.series[0].name == "controller.mu=0.01");
  CHECK(sp.series[1].x == std::vector<double>{0, 0.01, 0.02});
  hybridnav::pictures::CampaignPlotSettings opts;
  opts.size = {480, 300};
  const auto figures = hybridnav::pictures::write_campaign_plots(data, stats, g, opts);
  REQUIRE(figures.size() == 2);
  check_png(g / figures[0].file, 480, 300);
  check_png(g / figures[1].file, 480, 300);
}

TEST_CASE("a sweep over controller.type puts the controllers side by side", "[campaign][cli]") {
  TempDir tmp;
  const fs::path dir = tmp.path / "controllers";
  REQUIRE(run_hybridnav("sweep " + scenario() +
                            " --mode kinematic --set 'snapshots.times_s=[]' --set timing.duration_s=3"
                            " --set controller.type=hybrid,barrier_certificate,orca --set controller.mu=0.01,0.02"
                            " --perturb-poses 0.02 --runs 2 --seed 3 --quiet --out " +
                            dir.string(),
                        tmp.path)
              .code == 0);
  const std::string report = read_text(dir / "report.md");
  CHECK_THAT(report, Catch::Contains("## Controllers side by side"));
  CHECK_THAT(report, Catch::Contains("| # | controller.mu | hybrid: success | hybrid: collisions |"));
  CHECK_THAT(report, Catch::Contains("| orca: speed (m/s) | orca: laps/min |\n"));
  CHECK_THAT(report, Catch::Contains("| 2 | 0.02 | "));  // one row per value of the other axis
  CHECK_THAT(report, !Catch::Contains("saturation"));    // a physics column: not in kinematic mode
  for (const char* f :
       {"controllers_success_rate.png", "controllers_min_pair_distance.png", "controllers_time_to_converge.png",
        "controllers_mean_speed.png", "controllers_patrol_rate.png"}) {
    check_png(dir / f, 960, 600);
    CHECK_THAT(report, Catch::Contains(std::string("](") + f + ")"));
  }
  CHECK_FALSE(fs::exists(dir / "controllers_saturation_fraction.png"));  // kinematic mode

  // campaign.csv names each run's controller; the statistics group by it.
  const std::string csv = read_text(dir / "campaign.csv");
  CHECK_THAT(csv, Catch::Contains(",success,controller,sim_time_s,"));
  CHECK_THAT(csv, Catch::Contains(",barrier_certificate,"));
  const auto data = hybridnav::engine::collect_campaign({dir});
  const auto cmp = hybridnav::engine::controller_comparison(data);
  REQUIRE(cmp.has_value());
  CHECK(cmp->controllers == std::vector<std::string>{"hybrid", "barrier_certificate", "orca"});
  REQUIRE(cmp->rows.size() == 2);
  CHECK(cmp->rows[1].label == "controller.mu=0.02");
  for (const auto& row : cmp->rows) {
    for (const auto& g : row.groups) {
      CHECK(g.runs == 2);
      CHECK(g.mean_speed_mps.n == 2);
    }
  }
  for (const auto& rec : data.runs) {
    REQUIRE(rec.summary.controller.has_value());
    CHECK(std::string(hybridnav::controller::to_string(*rec.summary.controller)) ==
          cmp->controllers[data.plan.cell_coordinates(rec.run.cell)[2]]);
  }
  // A campaign that does not sweep controller.type has no such section.
  const fs::path plain = tmp.path / "plain";
  REQUIRE(run_hybridnav(small_sweep() + " --no-plots --out " + plain.string(), tmp.path).code == 0);
  CHECK_THAT(read_text(plain / "report.md"), !Catch::Contains("Controllers side by side"));
}
