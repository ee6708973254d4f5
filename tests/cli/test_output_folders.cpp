// What hybridnav does with folders it did not make, links, named pipes and long names: a user's
// files stay, a symlinked --out is followed, a pipe without a writer never blocks, and a name
// that would stall the pictures is refused with its place.

#include "cli_test_support.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using hybridnav::test::run_hybridnav;

namespace {

fs::path fresh(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("hybridnav-folders-" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kShort = " --mode kinematic --set timing.duration_s=1 --quiet";

}  // namespace

TEST_CASE("a sweep keeps a user's file in a run folder it (re)runs, and says so", "[cli][folders]") {
  const fs::path c = fresh("sweep-notes") / "C";
  fs::create_directories(c / "runs/000000");
  std::ofstream(c / "runs/000000/notes.txt") << "my notes";
  for (const char* force : {"", " --force"}) {
    INFO(force);
    const auto o = run_hybridnav("sweep scenarios/paper/example2.yaml --runs 1 --seed 1 --out " + c.string() + force +
                                 " --mode kinematic --set timing.duration_s=1");
    INFO(o.output);
    CHECK(o.status == 0);
    CHECK(text_of(c / "runs/000000/notes.txt") == "my notes");
    CHECK(fs::exists(c / "runs/000000/summary.json"));
  }
  // A rerun of that run (--retry-failed of a failed one is the same path) keeps the note too.
  fs::remove(c / "runs/000000/run.json");
  const auto again = run_hybridnav("sweep scenarios/paper/example2.yaml --runs 1 --seed 1 --out " + c.string() +
                                   " --mode kinematic --set timing.duration_s=1");
  INFO(again.output);
  CHECK(again.status == 0);
  CHECK_THAT(again.output, Catch::Contains("runs/000000/notes.txt"));
  CHECK(text_of(c / "runs/000000/notes.txt") == "my notes");
  CHECK(fs::exists(c / "runs/000000/run.json"));
}

TEST_CASE("run --force never replaces the files of a folder hybridnav did not make", "[cli][folders]") {
  const fs::path out = fresh("force-foreign") / "out";
  fs::create_directories(out);
  std::ofstream(out / "trajectory.csv") << "mine";
  const auto o = run_hybridnav("run scenarios/paper/example2.yaml --out " + out.string() + " --force" + kShort);
  CHECK(o.status == 2);
  CHECK_THAT(o.output, Catch::Contains("was not made by hybridnav") && Catch::Contains("trajectory.csv"));
  CHECK(text_of(out / "trajectory.csv") == "mine");
}

TEST_CASE("a symlinked --out is followed: the run lands in the folder it points to", "[cli][folders]") {
  const fs::path root = fresh("symlink");
  fs::create_directories(root / "target");
  fs::create_directory_symlink(root / "target", root / "link");
  const auto o = run_hybridnav("run scenarios/paper/example2.yaml --out " + (root / "link").string() + kShort);
  INFO(o.output);
  CHECK(o.status == 0);
  CHECK(fs::is_symlink(root / "link"));
  CHECK(fs::exists(root / "target/summary.json"));
  // A link to a file, or a dangling one, is refused.
  std::ofstream(root / "file") << "x";
  fs::create_symlink(root / "file", root / "to-file");
  const auto f = run_hybridnav("run scenarios/paper/example2.yaml --out " + (root / "to-file").string() + kShort);
  CHECK(f.status == 2);
  CHECK_THAT(f.output, Catch::Contains("is a symbolic link to") && Catch::Contains("not a folder"));
  CHECK(text_of(root / "file") == "x");
}

TEST_CASE("validate on a named pipe nobody writes to answers at once", "[cli][folders]") {
  const fs::path pipe = fresh("fifo") / "scenario.yaml";
  REQUIRE(::mkfifo(pipe.c_str(), 0600) == 0);
  const auto start = std::chrono::steady_clock::now();
  const auto o = run_hybridnav("validate " + pipe.string());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  CHECK(o.status == 2);
  CHECK_THAT(o.output, Catch::Contains("named pipe") && Catch::Contains("nothing written"));
  CHECK(s < 30.0);  // a hang would have hit ctest's timeout long before
}

TEST_CASE("a robot name of a megabyte is refused with its place", "[cli][folders]") {
  const fs::path dir = fresh("long-name");
  std::string text = text_of(std::string(HYBRIDNAV_SOURCE_DIR) + "/scenarios/paper/example2.yaml");
  const std::string first = "  - {x_m: -0.5, y_m: 0.5, theta_rad: 0}";
  const auto at = text.find(first);
  REQUIRE(at != std::string::npos);
  text.replace(at, first.size(), "  - {name: " + std::string(1 << 20, 'x') + ", x_m: -0.5, y_m: 0.5, theta_rad: 0}");
  std::ofstream(dir / "s.yaml") << text;
  const auto start = std::chrono::steady_clock::now();
  const auto o = run_hybridnav("validate " + (dir / "s.yaml").string() + " 2>&1 | head -c 4000");
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < 30.0);
  CHECK_THAT(o.output,
             Catch::Contains("s.yaml:24:") && Catch::Contains("robots[1].name") && Catch::Contains("at most 40"));
  const auto line = run_hybridnav("run scenarios/paper/example2.yaml --out " + (dir / "never").string() +
                                  " --set 'robots[2].name=a\tb'" + kShort);
  CHECK(line.status == 2);
  CHECK_THAT(line.output, Catch::Contains("robots[2].name") && Catch::Contains("one line"));
  CHECK_FALSE(fs::exists(dir / "never"));
}
