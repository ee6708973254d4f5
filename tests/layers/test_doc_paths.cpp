// Every code path a doc cites exists: README.md and docs/*.md name files and folders of the tree
// in `backticks` and in links; a move or rename that leaves a doc pointing at nothing fails here.

#include "test_files.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

// The tree's top-level folders a doc may point into.
const std::vector<std::string> kRoots{"common",   "controller", "worlds",  "robots",  "render",    "engine",
                                      "pictures", "cli",        "python",  "cmake",   "scenarios", "tests",
                                      "bench",    "docs",       "scripts", "examples"};

// The paths a doc cites: whitespace-separated words in `code spans` and link targets, without
// trailing punctuation, "'s" or ":line"; only those under kRoots and without placeholders.
std::vector<std::string> cited_paths(const std::string& text, const fs::path& doc_dir) {
  std::vector<std::string> words;
  static const std::regex code(R"(`([^`\n]+)`)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), code); it != std::sregex_iterator(); ++it) {
    std::istringstream in((*it)[1].str());
    for (std::string w; in >> w;) words.push_back(w);
  }
  static const std::regex link(R"(\]\(([^)\s#]+))");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), link); it != std::sregex_iterator(); ++it) {
    const std::string target = (*it)[1];
    if (target.find("://") != std::string::npos) continue;
    words.push_back((doc_dir / target).lexically_normal().generic_string());
  }
  std::vector<std::string> paths;
  static const std::regex placeholder(R"([{}<>$*]|NNNN|\.\.\.|TARGET|PID)");
  for (std::string w : words) {
    while (!w.empty() && std::string(".,:;()\"'").find(w.back()) != std::string::npos) w.pop_back();
    while (!w.empty() && std::string("(\"'").find(w.front()) != std::string::npos) w.erase(0, 1);
    if (w.size() > 2 && w.ends_with("'s")) w.resize(w.size() - 2);
    w = std::regex_replace(w, std::regex(R"(:[0-9]+$)"), "");
    const bool in_tree =
        std::any_of(kRoots.begin(), kRoots.end(), [&](const std::string& r) { return w.starts_with(r + "/"); });
    if (in_tree && !std::regex_search(w, placeholder)) paths.push_back(w);
  }
  return paths;
}

}  // namespace

TEST_CASE("docs: the paths a doc cites are read from its code spans and links", "[docs]") {
  const auto p = cited_paths(
      "see `engine/run.cpp:12`, `tests/fuzz/corpus/TARGET/` and [x](../cli/main.cpp); "
      "`build/hybridnav run scenarios/paper/example1.yaml`, engine/run_folder's `StagedRunFolder`",
      "docs");
  REQUIRE(p.size() == 3);
  CHECK(p[0] == "engine/run.cpp");
  CHECK(p[1] == "scenarios/paper/example1.yaml");
  CHECK(p[2] == "cli/main.cpp");
}

TEST_CASE("docs: every code path README.md and docs/*.md cite exists", "[docs]") {
  const fs::path root(HYBRIDNAV_SOURCE_DIR);
  std::vector<fs::path> docs{root / "README.md"};
  for (const auto& e : fs::directory_iterator(root / "docs")) {
    if (e.path().extension() == ".md") docs.push_back(e.path());
  }
  std::size_t checked = 0;
  for (const fs::path& doc : docs) {
    const fs::path dir = fs::relative(doc.parent_path(), root);
    for (const std::string& p : cited_paths(hybridnav::test::read_text(doc), dir)) {
      ++checked;
      INFO(fs::relative(doc, root).generic_string() << " cites " << p);
      CHECK(fs::exists(root / p));
    }
  }
  CHECK(checked > 100);
}
