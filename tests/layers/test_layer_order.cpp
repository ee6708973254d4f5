// The layer rule, enforced rather than only commented: a source file in layer L includes headers
// of L and of the layers before L in CMakeLists.txt's add_subdirectory order only; render/
// includes no other layer but the base layer common/; nothing in engine/ outside engine/campaigns/ includes engine/campaigns/.

#include "test_files.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using hybridnav::test::read_text;

/// The layers in include order: the top-level folders that CMakeLists.txt adds as subdirectories,
/// in the order it adds them (tests/ and bench/ are not layers: they may include anything).
std::vector<std::string> layer_order(const std::string& cmake_text) {
  std::vector<std::string> layers;
  static const std::regex add(R"(^\s*add_subdirectory\(\s*([A-Za-z_]+)\s*\))");
  std::istringstream lines(cmake_text);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, add)) continue;
    const std::string name = m[1];
    if (name != "tests" && name != "bench") layers.push_back(name);
  }
  return layers;
}

struct SourceFile {
  std::string path;  // relative to the source root, e.g. "engine/run.cpp"
  std::string text;
};

/// Every include of a project header that breaks the rule, as "file: includes \"header\" (why)".
std::vector<std::string> layer_violations(const std::vector<std::string>& order, const std::vector<SourceFile>& files) {
  static const std::regex include(R"(^\s*#\s*include\s*\"([A-Za-z_]+)/([^\"]+)\")");
  std::vector<std::string> found;
  const auto rank = [&order](const std::string& layer) {
    return static_cast<long>(std::find(order.begin(), order.end(), layer) - order.begin());
  };
  for (const SourceFile& f : files) {
    const std::string layer = f.path.substr(0, f.path.find('/'));
    const long own = rank(layer);
    if (own == static_cast<long>(order.size())) continue;  // not in a layer
    std::istringstream lines(f.text);
    for (std::string line; std::getline(lines, line);) {
      std::smatch m;
      if (!std::regex_search(line, m, include)) continue;
      const std::string target = m[1];
      const std::string header = target + "/" + std::string(m[2]);
      const long other = rank(target);
      if (other == static_cast<long>(order.size())) continue;  // not a layer's header
      const std::string where = f.path + ": includes \"" + header + "\"";
      if (layer == "render" && target != "render" && target != "common") {
        found.push_back(where + " (render/ includes no other layer but common/)");
      } else if (other > own) {
        found.push_back(where + " (" + target + "/ comes after " + layer + "/ in the layer order)");
      } else if (target == "engine" && header.starts_with("engine/campaigns/") && layer == "engine" &&
                 !f.path.starts_with("engine/campaigns/")) {
        found.push_back(where + " (the run engine does not include the campaigns)");
      }
    }
  }
  return found;
}

std::vector<SourceFile> project_sources(const fs::path& root, const std::vector<std::string>& layers) {
  std::vector<SourceFile> files;
  for (const std::string& layer : layers) {
    if (!fs::is_directory(root / layer)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root / layer)) {
      const std::string ext = entry.path().extension().string();
      if (!entry.is_regular_file() || (ext != ".cpp" && ext != ".hpp")) continue;
      files.push_back({fs::relative(entry.path(), root).generic_string(), read_text(entry.path())});
    }
  }
  std::sort(files.begin(), files.end(), [](const SourceFile& a, const SourceFile& b) { return a.path < b.path; });
  return files;
}

}  // namespace

TEST_CASE("layer order: the checker finds each kind of violation", "[layers]") {
  const std::vector<std::string> order{"common", "controller", "worlds", "robots", "render", "engine", "pictures", "cli"};
  const std::vector<SourceFile> files{
      {"controller/a.cpp", "#include \"controller/b.hpp\"\n#include <vector>\n"},        // fine
      {"controller/c.cpp", "#include \"worlds/scenario.hpp\"\n"},                          // upward
      {"render/d.cpp", "  #  include \"controller/polynomial.hpp\"\n"},                   // render uses common only
      {"render/k.cpp", "#include \"common/file_output.hpp\"\n"},                           // fine
      {"common/l.cpp", "#include \"render/image.hpp\"\n"},                                 // upward
      {"engine/e.cpp", "#include \"engine/campaigns/campaign_plan.hpp\"\n"},              // campaigns
      {"engine/campaigns/f.cpp", "#include \"engine/run.hpp\"\n#include \"engine/campaigns/g.hpp\"\n"},  // fine
      {"cli/h.cpp", "#include \"pictures/run_pictures.hpp\"\n#include \"render/frame.hpp\"\n"},        // fine
      {"pictures/i.cpp", "#include \"cli/commands.hpp\"\n"},                              // upward
      {"tests/j.cpp", "#include \"cli/commands.hpp\"\n"},                                 // tests: free
  };
  const auto found = layer_violations(order, files);
  REQUIRE(found.size() == 5);
  CHECK_THAT(found[0], Catch::StartsWith("controller/c.cpp: includes \"worlds/scenario.hpp\""));
  CHECK_THAT(found[1], Catch::Contains("render/ includes no other layer but common/"));
  CHECK_THAT(found[2], Catch::StartsWith("common/l.cpp: includes \"render/image.hpp\""));
  CHECK_THAT(found[3], Catch::Contains("does not include the campaigns"));
  CHECK_THAT(found[4], Catch::Contains("cli/ comes after pictures/"));
}

TEST_CASE("layer order: every #include of the sources follows CMakeLists.txt", "[layers]") {
  const fs::path root(HYBRIDNAV_SOURCE_DIR);
  const std::vector<std::string> order = layer_order(read_text(root / "CMakeLists.txt"));
  // The order the design names; a new layer must be placed in CMakeLists.txt deliberately.
  const std::vector<std::string> expected{"common", "controller", "worlds", "robots", "render",
                                          "engine", "pictures",   "view",   "cli",    "python"};
  REQUIRE(order == expected);
  const auto files = project_sources(root, order);
  REQUIRE(files.size() > 100);
  const auto found = layer_violations(order, files);
  for (const auto& v : found) UNSCOPED_INFO(v);
  CHECK(found.empty());
}
