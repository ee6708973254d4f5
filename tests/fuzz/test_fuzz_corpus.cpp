// The fuzzers' committed inputs replayed through the same entry points with the normal build
// (tests/fuzz/fuzz_entry_points.hpp): the seed corpus (tests/fuzz/corpus/TARGET/) and every
// input a fuzzer found a defect with (tests/fuzz/regressions/TARGET/, one file per fixed finding),
// so that they are checked in CI without clang too.

#include "fuzz_entry_points.hpp"

#include "test_files.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using hybridnav::fuzz::ContractViolation;

namespace {

// The files of corpus/TARGET and regressions/TARGET, sorted.
std::vector<fs::path> inputs_of(const std::string& target, const std::string& kind) {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(HYBRIDNAV_SOURCE_DIR) / "tests" / "fuzz" / kind / target;
  if (!fs::is_directory(dir)) return files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().filename() != "README.md") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

void replay(const std::string& target, const std::function<void(const std::string&)>& check, std::size_t min_seeds) {
  const auto seeds = inputs_of(target, "corpus");
  CHECK(seeds.size() >= min_seeds);
  for (const std::string kind : {"corpus", "regressions"}) {
    for (const auto& file : inputs_of(target, kind)) {
      INFO(file.string());
      const std::string data = hybridnav::test::read_text(file);
      const auto start = std::chrono::steady_clock::now();
      try {
        check(data);
      } catch (const ContractViolation& v) {
        FAIL_CHECK(v.what);
      }
      // The fuzzers' hang limit is 10 s with sanitizers; an optimized build takes a fraction of it.
      CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < 5.0);
    }
  }
}

}  // namespace

TEST_CASE("fuzz corpus: scenario loader with --set overrides", "[fuzz]") {
  replay(
      "scenario", [](const std::string& d) { hybridnav::fuzz::check_scenario_input(d); }, 20);
}

TEST_CASE("fuzz corpus: polynomial parser", "[fuzz]") {
  replay(
      "polynomial", [](const std::string& d) { hybridnav::fuzz::check_polynomial_input(d); }, 20);
}

TEST_CASE("fuzz corpus: run-folder readers of render and merge", "[fuzz]") {
  const hybridnav::fuzz::ScratchFolder scratch("replay-run");
  replay(
      "run_folder", [&](const std::string& d) { hybridnav::fuzz::check_run_folder_input(d, scratch.dir); }, 3);
}

TEST_CASE("fuzz corpus: plan.json and the campaign folder merge reads", "[fuzz]") {
  const hybridnav::fuzz::ScratchFolder scratch("replay-plan");
  replay(
      "plan", [&](const std::string& d) { hybridnav::fuzz::check_plan_input(d, scratch.dir); }, 3);
}

TEST_CASE("fuzz corpus: the input formats split as documented", "[fuzz]") {
  const auto [text, sets] = hybridnav::fuzz::split_scenario_input("version: 1\n#--set\nseed=3\nnoise.pose_sigma_m=0.1");
  CHECK(text == "version: 1\n");
  CHECK(sets == std::vector<std::string>{"seed=3", "noise.pose_sigma_m=0.1"});
  const auto files = hybridnav::fuzz::split_files("ignored\n==> a.csv <==\nx,y\n1,2\n==> b.json <==\n{}");
  REQUIRE(files.size() == 2);
  CHECK(files[0] == std::pair<std::string, std::string>{"a.csv", "x,y\n1,2\n"});
  CHECK(files[1] == std::pair<std::string, std::string>{"b.json", "{}"});
  CHECK(hybridnav::fuzz::has_non_finite_cell("a,b\n1,nan\n"));
  CHECK(hybridnav::fuzz::has_non_finite_cell("a,b\n-inf,2"));
  CHECK_FALSE(hybridnav::fuzz::has_non_finite_cell("a,b\ninfo,\"x,nan,\"\"inf\"\"\"\n"));
}

TEST_CASE("fuzz regressions: a plotted field that is not a number is refused with its file and line", "[fuzz]") {
  const hybridnav::fuzz::ScratchFolder scratch("replay-plots");
  const fs::path regressions = fs::path(HYBRIDNAV_SOURCE_DIR) / "tests" / "fuzz" / "regressions" / "run_folder";
  const auto message_of = [&](const std::string& name) {
    const auto files = hybridnav::fuzz::split_files(hybridnav::test::read_text(regressions / name));
    hybridnav::fuzz::write_files(scratch.dir, files, std::regex(".*"));
    try {
      (void)hybridnav::pictures::run_plots(hybridnav::pictures::read_run_series({scratch.dir}));
    } catch (const hybridnav::pictures::PictureInputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK(message_of("events_jump_time_1e999") ==
        (scratch.dir / "events.csv").string() + ":7: the time '1e999' of a jump is not a finite number");
  CHECK(message_of("timeseries_V_not_a_number") ==
        (scratch.dir / "timeseries.csv").string() + ":2: 'abc' in column 'V' is not a finite number");
}
