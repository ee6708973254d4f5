// The layer rule, enforced rather than only commented: the layer graph is declared once, in
// CMakeLists.txt's HYBRIDNAV_LAYER_GRAPH (which layer may include which); a source file of layer L
// includes headers of L and of the layers the graph lists for L only, and the layers are added
// to the build in an order that has every layer after the ones it uses. engine/campaigns/ is a
// layer of its own (the rest of engine/ does not include it).

#include "test_files.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using hybridnav::test::read_text;

/// Which layer may include which: layer -> the layers it may include (not itself).
using LayerGraph = std::map<std::string, std::set<std::string>>;

/// The graph of CMakeLists.txt's set(HYBRIDNAV_LAYER_GRAPH "layer: uses ..." ...) block.
LayerGraph declared_graph(const std::string& cmake_text) {
  const auto start = cmake_text.find("set(HYBRIDNAV_LAYER_GRAPH");
  if (start == std::string::npos) throw std::runtime_error("CMakeLists.txt declares no HYBRIDNAV_LAYER_GRAPH");
  const auto end = cmake_text.find(')', start);
  const std::string block = cmake_text.substr(start, end - start);
  LayerGraph graph;
  static const std::regex entry(R"re("([A-Za-z_/]+):([^"]*)")re");
  for (auto it = std::sregex_iterator(block.begin(), block.end(), entry); it != std::sregex_iterator(); ++it) {
    std::set<std::string>& uses = graph[(*it)[1]];
    std::istringstream words((*it)[2].str());
    for (std::string w; words >> w;) uses.insert(w);
  }
  return graph;
}

/// The top-level folders CMakeLists.txt adds as subdirectories, in order (tests/ and bench/ are
/// not layers: they may include anything).
std::vector<std::string> build_order(const std::string& cmake_text) {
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

/// The layer of a path ("engine/run.cpp" -> "engine", "engine/campaigns/x.hpp" -> "engine/campaigns"),
/// or "" when it is in none.
std::string layer_of(const LayerGraph& graph, const std::string& path) {
  for (const auto& [layer, uses] : graph) {
    if (layer.find('/') != std::string::npos && path.starts_with(layer + "/")) return layer;
  }
  const std::string top = path.substr(0, path.find('/'));
  return graph.count(top) ? top : "";
}

struct SourceFile {
  std::string path;  // relative to the source root, e.g. "engine/run.cpp"
  std::string text;
};

/// Every include of a project header the graph has no arrow for, as "file: includes \"header\" (why)".
std::vector<std::string> layer_violations(const LayerGraph& graph, const std::vector<SourceFile>& files) {
  static const std::regex include(R"(^\s*#\s*include\s*\"([A-Za-z_]+/[^\"]+)\")");
  std::vector<std::string> found;
  for (const SourceFile& f : files) {
    const std::string layer = layer_of(graph, f.path);
    if (layer.empty()) continue;
    std::istringstream lines(f.text);
    for (std::string line; std::getline(lines, line);) {
      std::smatch m;
      if (!std::regex_search(line, m, include)) continue;
      const std::string header = m[1];
      const std::string target = layer_of(graph, header);
      if (target.empty() || target == layer || graph.at(layer).count(target)) continue;
      found.push_back(f.path + ": includes \"" + header + "\" (the layer graph has no arrow " + layer + " -> " +
                      target + ")");
    }
  }
  std::sort(found.begin(), found.end());
  return found;
}

/// The problems of a graph against the build order: a layer used but not declared, a layer added
/// before one it uses, a top-level layer the build does not add.
std::vector<std::string> graph_problems(const LayerGraph& graph, const std::vector<std::string>& order) {
  std::vector<std::string> found;
  const auto rank = [&order](const std::string& layer) {
    const std::string top = layer.substr(0, layer.find('/'));
    return static_cast<long>(std::find(order.begin(), order.end(), top) - order.begin());
  };
  for (const auto& [layer, uses] : graph) {
    if (rank(layer) == static_cast<long>(order.size())) found.push_back(layer + " is not added by CMakeLists.txt");
    for (const std::string& u : uses) {
      if (!graph.count(u))
        found.push_back(layer + " uses " + u + ", which is not a declared layer");
      else if (u.find('/') == std::string::npos && rank(u) >= rank(layer) && u != layer.substr(0, layer.find('/')))
        found.push_back(layer + " uses " + u + ", which CMakeLists.txt adds after it");
    }
  }
  for (const std::string& l : order) {
    if (!graph.count(l)) found.push_back(l + "/ is added to the build but not in HYBRIDNAV_LAYER_GRAPH");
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

TEST_CASE("layer graph: the checker finds each arrow the graph does not have", "[layers]") {
  const LayerGraph graph = declared_graph(R"(
set(HYBRIDNAV_LAYER_GRAPH
  "common:"
  "controller: common"
  "worlds: common controller"
  "robots: common worlds"
  "render: common"
  "engine: common controller worlds robots"
  "engine/campaigns: common engine"
  "pictures: common engine engine/campaigns render"
  "cli: common engine pictures render"
)
)");
  REQUIRE(graph.size() == 9);
  CHECK(graph.at("common").empty());
  CHECK(graph.at("pictures").count("engine/campaigns"));
  const std::vector<SourceFile> files{
      {"controller/a.cpp", "#include \"controller/b.hpp\"\n#include <vector>\n#include \"common/x.hpp\"\n"},  // fine
      {"controller/c.cpp", "#include \"worlds/scenario.hpp\"\n"},                                             // upward
      {"render/d.cpp", "  #  include \"controller/polynomial.hpp\"\n"},       // no arrow
      {"robots/k.cpp", "#include \"controller/number_text.hpp\"\n"},          // no arrow (downward)
      {"common/l.cpp", "#include \"render/image.hpp\"\n"},                    // upward
      {"engine/e.cpp", "#include \"engine/campaigns/campaign_plan.hpp\"\n"},  // campaigns
      {"engine/m.cpp", "#include \"render/plot.hpp\"\n"},                     // no arrow (downward)
      {"engine/campaigns/f.cpp", "#include \"engine/run.hpp\"\n#include \"engine/campaigns/g.hpp\"\n"},  // fine
      {"cli/h.cpp", "#include \"pictures/run_pictures.hpp\"\n#include \"render/frame.hpp\"\n"},          // fine
      {"pictures/i.cpp", "#include \"cli/commands.hpp\"\n"},                                             // upward
      {"tests/j.cpp", "#include \"cli/commands.hpp\"\n"},                                                // tests: free
  };
  const auto found = layer_violations(graph, files);
  REQUIRE(found.size() == 7);
  CHECK_THAT(found[0], Catch::StartsWith("common/l.cpp: includes \"render/image.hpp\"") &&
                           Catch::Contains("no arrow common -> render"));
  CHECK_THAT(found[1], Catch::StartsWith("controller/c.cpp: includes \"worlds/scenario.hpp\""));
  CHECK_THAT(found[2], Catch::Contains("no arrow engine -> engine/campaigns"));
  CHECK_THAT(found[3], Catch::Contains("no arrow engine -> render"));
  CHECK_THAT(found[4], Catch::Contains("no arrow pictures -> cli"));
  CHECK_THAT(found[5], Catch::Contains("no arrow render -> controller"));
  CHECK_THAT(found[6], Catch::Contains("no arrow robots -> controller"));
  // Against the build order: a layer added before one it uses, one not declared.
  const auto problems = graph_problems(
      graph, {"common", "controller", "robots", "worlds", "render", "engine", "pictures", "cli", "python"});
  REQUIRE(problems.size() == 2);
  CHECK_THAT(problems[0], Catch::Contains("robots uses worlds, which CMakeLists.txt adds after it"));
  CHECK_THAT(problems[1], Catch::Contains("python/ is added to the build but not in HYBRIDNAV_LAYER_GRAPH"));
}

TEST_CASE("layer graph: every #include of the sources has an arrow in CMakeLists.txt's graph", "[layers]") {
  const fs::path root(HYBRIDNAV_SOURCE_DIR);
  const std::string cmake = read_text(root / "CMakeLists.txt");
  const LayerGraph graph = declared_graph(cmake);
  const std::vector<std::string> order = build_order(cmake);
  // The layers the design names; a new layer must be declared deliberately.
  const std::vector<std::string> expected{"common", "controller", "worlds", "robots", "render",
                                          "engine", "pictures",   "view",   "cli",    "python"};
  REQUIRE(order == expected);
  const auto problems = graph_problems(graph, order);
  for (const auto& p : problems) UNSCOPED_INFO(p);
  CHECK(problems.empty());
  const auto files = project_sources(root, order);
  REQUIRE(files.size() > 100);
  REQUIRE(std::any_of(files.begin(), files.end(), [](const SourceFile& f) { return f.path.starts_with("python/"); }));
  REQUIRE(std::any_of(files.begin(), files.end(), [](const SourceFile& f) { return f.path.starts_with("pictures/"); }));
  const auto found = layer_violations(graph, files);
  for (const auto& v : found) UNSCOPED_INFO(v);
  CHECK(found.empty());
}
