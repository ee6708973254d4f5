// What a full disk, an I/O error or a second writer does to hybridnav's outputs, tried on the
// real executable: a test-only LD_PRELOAD library (fault_injection.cpp) makes the n-th write,
// fsync, rename, mkdir or file creation below a folder fail, swept over every such call of a short
// physics run, a render and a 4-run sweep. Each must leave the old state or a complete new one,
// never a mix, and exit with the I/O status 3.

#include "cli/cli_test_support.hpp"
#include "render/png_file.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <sys/mount.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using Outcome = hybridnav::test::CliOutcome;

Outcome shell(const std::string& cmd) { return hybridnav::test::run_shell(cmd); }

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

const std::string kBinary = HYBRIDNAV_BINARY;
const fs::path kSource = HYBRIDNAV_SOURCE_DIR;
const std::string kScenario = (kSource / "scenarios/paper/experiment2.yaml").string();

// A fresh folder for one test, below which every counted call is made.
fs::path fresh_root(const std::string& name) {
  const fs::path root = fs::temp_directory_path() / ("hybridnav-faults-" + std::to_string(::getpid())) / name;
  fs::remove_all(root);
  fs::create_directories(root);
  return fs::canonical(root);
}

// `hybridnav ARGS` with the n-th counted call below root failing (n = 0: none), counting into
// count_file when given.
Outcome hybridnav_with_fault(const fs::path& root, const std::string& args, long n, const std::string& error = "ENOSPC",
                             const fs::path& count_file = {}) {
  std::string env = "LD_PRELOAD=" + quoted(HYBRIDNAV_FAULT_LIBRARY) + " HYBRIDNAV_FAULT_DIR=" + quoted(root) +
                    " HYBRIDNAV_FAULT_ERRNO=" + error;
  if (n > 0) env += " HYBRIDNAV_FAULT_AT=" + std::to_string(n);
  if (!count_file.empty()) env += " HYBRIDNAV_FAULT_COUNT_FILE=" + quoted(count_file);
  return shell(env + " '" + kBinary + "' " + args);
}

// How many counted calls the command makes when nothing fails.
long counted_calls(const fs::path& root, const std::string& args) {
  const fs::path count = root.parent_path() / (root.filename().string() + ".count");
  const Outcome o = hybridnav_with_fault(root, args, 0, "ENOSPC", count);
  INFO(o.output);
  REQUIRE(o.status == 0);
  std::ifstream in(count);
  long n = 0;
  in >> n;
  return n;
}

// Every file below dir (names relative to it) with its bytes.
std::map<std::string, std::string> contents(const fs::path& dir) {
  std::map<std::string, std::string> files;
  if (!fs::exists(dir)) return files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    files[fs::relative(e.path(), dir).string()] = s.str();
  }
  return files;
}

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

const char* error_for(long n) { return n % 2 == 1 ? "ENOSPC" : "EIO"; }

// A complete run folder: its summary parses and names the run's status, and the CSVs end in a
// line break.
void require_complete_run(const fs::path& dir) {
  INFO(dir.string());
  REQUIRE(fs::exists(dir / "summary.json"));
  std::ifstream in(dir / "summary.json");
  const auto j = nlohmann::json::parse(in);
  CHECK(j.contains("status"));
  for (const char* csv : {"trajectory.csv", "events.csv"}) {
    if (!fs::exists(dir / csv)) continue;
    std::ifstream c(dir / csv, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(c)), std::istreambuf_iterator<char>());
    CHECK((!text.empty() && text.back() == '\n'));
  }
}

const std::string kShortRun = " --set timing.duration_s=0.5 --quiet";

}  // namespace

TEST_CASE("a run whose n-th write fails leaves no --out at all, for every n", "[faults]") {
  const fs::path root = fresh_root("fresh-run");
  const fs::path out = root / "run";
  const std::string args = "run '" + kScenario + "' --out " + quoted(out) + kShortRun;
  const long calls = counted_calls(root, args);
  INFO("counted calls: " << calls);
  REQUIRE(calls > 10);
  fs::remove_all(out);
  for (long n = 1; n <= calls; ++n) {
    const Outcome o = hybridnav_with_fault(root, args, n, error_for(n));
    INFO("failing call " << n << " of " << calls << ": " << o.output);
    CHECK(o.status == 3);
    CHECK_THAT(o.output, Catch::Contains(error_for(n)));
    CHECK(entries(root).empty());  // no --out, no staging folder, no lock file
    fs::remove_all(out);
  }
}

TEST_CASE("run --force over a complete run keeps it byte for byte when any write fails", "[faults]") {
  const fs::path root = fresh_root("force-run");
  const fs::path out = root / "run";
  REQUIRE(hybridnav_with_fault(
              root, "run '" + kScenario + "' --out " + quoted(out) + " --set timing.duration_s=0.4 --quiet", 0)
              .status == 0);
  const auto before = contents(out);
  REQUIRE(before.count("summary.json") == 1);
  const std::string args = "run '" + kScenario + "' --out " + quoted(out) + " --force" + kShortRun;
  const fs::path copy = root.parent_path() / "force-run-copy";
  fs::remove_all(copy);
  fs::copy(out, copy, fs::copy_options::recursive);
  const long calls = counted_calls(root, args);
  REQUIRE(calls > 10);
  for (long n = 1; n <= calls; ++n) {
    fs::remove_all(out);
    fs::copy(copy, out, fs::copy_options::recursive);
    const Outcome o = hybridnav_with_fault(root, args, n, error_for(n));
    INFO("failing call " << n << " of " << calls << ": " << o.output);
    CHECK(o.status == 3);
    CHECK(contents(out) == before);
    CHECK(entries(root) == std::vector<std::string>{"run"});
  }
  // And without a failure the new run replaces the old one.
  const Outcome ok = hybridnav_with_fault(root, args, 0);
  CHECK(ok.status == 0);
  CHECK(contents(out) != before);
  require_complete_run(out);
}

TEST_CASE("a render whose n-th write fails leaves every picture old or whole", "[faults]") {
  const fs::path root = fresh_root("render");
  const fs::path run = root / "run";
  REQUIRE(hybridnav_with_fault(root, "run '" + kScenario + "' --out " + quoted(run) + kShortRun, 0).status == 0);
  const std::string args = "render " + quoted(run) + " --overview --at 0 0.25 --quiet";
  REQUIRE(hybridnav_with_fault(root, args, 0).status == 0);  // the old pictures
  auto run_files = contents(run);
  const long calls = counted_calls(root, args);
  REQUIRE(calls >= 3);
  for (long n = 1; n <= calls; ++n) {
    const Outcome o = hybridnav_with_fault(root, args, n, error_for(n));
    INFO("failing call " << n << " of " << calls << ": " << o.output);
    CHECK(o.status == 3);
    const auto now = contents(run);
    REQUIRE(now.size() == run_files.size());  // no temporary file left
    for (const auto& [name, bytes] : now) {
      INFO(name);
      if (name.ends_with(".png")) {
        CHECK_NOTHROW(hybridnav::render::read_png((run / name).string()));  // whole
      } else {
        CHECK(bytes == run_files.at(name));  // the run's own files are not touched
      }
    }
  }
}

TEST_CASE("a sweep whose n-th write fails leaves every run folder complete or absent and resumes", "[faults]") {
  const fs::path root = fresh_root("sweep");
  const fs::path dir = root / "campaign";
  const std::string args =
      "sweep '" + kScenario + "' --mode kinematic --runs 4 --seed 1 -j 1 --out " + quoted(dir) + kShortRun;
  const long calls = counted_calls(root, args);
  REQUIRE(calls > 20);
  std::vector<long> tried;
  for (long n = 1; n <= calls; n += std::max<long>(1, calls / 24)) tried.push_back(n);
  tried.push_back(calls);
  for (long n : tried) {
    fs::remove_all(dir);
    const Outcome o = hybridnav_with_fault(root, args, n, error_for(n));
    INFO("failing call " << n << " of " << calls << ": " << o.output);
    CHECK(o.status == 3);
    if (fs::exists(dir / "runs")) {
      for (const auto& name : entries(dir / "runs")) {
        INFO(name);
        CHECK_FALSE(name.ends_with(".tmp"));
        if (name.starts_with(".")) continue;
        require_complete_run(dir / "runs" / name);
        CHECK(fs::exists(dir / "runs" / name / "run.json"));
      }
    }
    const Outcome resumed = hybridnav_with_fault(root, args, 0);
    INFO(resumed.output);
    CHECK(resumed.status == 0);
    CHECK(entries(dir / "runs") == std::vector<std::string>{"000000", "000001", "000002", "000003"});
  }
}

TEST_CASE("a run and a sweep on a real 2 MB file system that fills up", "[faults]") {
  const fs::path mnt = fresh_root("tmpfs");
  if (::geteuid() != 0 || ::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=2m") != 0) {
    WARN("skipped: mounting a 2 MB tmpfs needs root and CAP_SYS_ADMIN here");
    return;
  }
  struct Unmount {
    fs::path p;
    ~Unmount() { ::umount(p.c_str()); }
  } unmount{mnt};
  const Outcome run = shell("'" + kBinary + "' run '" + kScenario + "' --out " + quoted(mnt / "run") +
                            " --set timing.duration_s=400 --quiet");
  INFO(run.output);
  CHECK(run.status == 3);
  CHECK_THAT(run.output, Catch::Contains("ENOSPC"));
  CHECK(entries(mnt).empty());
  const Outcome sweep = shell("'" + kBinary + "' sweep '" + kScenario + "' --runs 6 --seed 1 -j 2 --out " +
                              quoted(mnt / "campaign") + " --set timing.duration_s=150 --quiet");
  INFO(sweep.output);
  CHECK(sweep.status == 3);
  for (const auto& name : entries(mnt / "campaign" / "runs")) {
    INFO(name);
    CHECK_FALSE(name.ends_with(".tmp"));
    if (!name.starts_with(".")) require_complete_run(mnt / "campaign" / "runs" / name);
  }
}

TEST_CASE("two runs into one --out at once: one complete result, 20 tries", "[concurrency]") {
  const fs::path root = fresh_root("two-runs");
  for (int attempt = 0; attempt < 20; ++attempt) {
    const fs::path out = root / ("run" + std::to_string(attempt));
    const std::string force = attempt % 2 == 0 ? "" : " --force";
    const std::string one = "'" + kBinary + "' run '" + kScenario + "' --out " + quoted(out) + force +
                            " --set timing.duration_s=40 --quiet";
    const Outcome o =
        shell("(" + one + " > " + quoted(root / "a.log") + " 2>&1; echo $? > " + quoted(root / "a.rc") + ") & (" + one +
              " > " + quoted(root / "b.log") + " 2>&1; echo $? > " + quoted(root / "b.rc") + ") & wait");
    int a = -1, b = -1;
    std::ifstream(root / "a.rc") >> a;
    std::ifstream(root / "b.rc") >> b;
    INFO("attempt " << attempt << force << ": exit " << a << " and " << b);
    // One wrote; the other was told --out is in use, or (without --force) that it is not empty,
    // or (with --force) replaced it afterwards with an equal run.
    CHECK((a == 0 || b == 0));
    CHECK((a == 0 || a == 2));
    CHECK((b == 0 || b == 2));
    require_complete_run(out);
    for (const auto& name : entries(root)) {
      CHECK(name.find(".tmp.") == std::string::npos);
      CHECK_FALSE(name.ends_with(".lock"));
    }
  }
}

TEST_CASE("two identical sweeps into one folder at once: every run once, 20 tries", "[concurrency]") {
  const fs::path root = fresh_root("two-sweeps");
  const auto sweep_args = [&](const fs::path& dir) {
    return "'" + kBinary + "' sweep '" + kScenario + "' --mode kinematic --runs 4 --seed 1 -j 1 --out " + quoted(dir) +
           " --set timing.duration_s=20 --quiet";
  };
  REQUIRE(shell(sweep_args(root / "alone")).status == 0);
  const auto alone = contents(root / "alone");
  for (int attempt = 0; attempt < 20; ++attempt) {
    const fs::path dir = root / ("c" + std::to_string(attempt));
    const std::string one = sweep_args(dir);
    shell("(" + one + "; echo $? > " + quoted(root / "a.rc") + ") & (" + one + "; echo $? > " + quoted(root / "b.rc") +
          ") & wait");
    int a = -1, b = -1;
    std::ifstream(root / "a.rc") >> a;
    std::ifstream(root / "b.rc") >> b;
    INFO("attempt " << attempt << ": exit " << a << " and " << b);
    CHECK(a == 0);
    CHECK(b == 0);
    CHECK(entries(dir / "runs") == std::vector<std::string>{"000000", "000001", "000002", "000003"});
    const auto both = contents(dir);
    // The same campaign as one sweep alone: the run results and the merged table.
    for (const char* f : {"campaign.csv", "cells.csv", "runs/000000/trajectory.csv", "runs/000003/events.csv"}) {
      INFO(f);
      REQUIRE(both.count(f) == 1);
      CHECK(both.at(f) == alone.at(f));
    }
  }
}
