#pragma once
// Reading a whole file in the tests (every test program has tests/ on its include path), and the
// key tables of a doc (docs/scenarios.md, docs/outputs.md, docs/campaigns.md).

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace hybridnav::test {

/// The bytes of the file at path ("" if it cannot be opened).
inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The first table after the line "### heading..." of a markdown doc (its contiguous lines starting
/// with '|'), or "(no heading ...)".
inline std::string doc_table(const std::string& doc, const std::string& heading) {
  const std::string marker = "\n### " + heading;
  const auto at = doc.find(marker);
  if (at == std::string::npos) return "(no heading " + marker.substr(1) + ")";
  std::istringstream in(doc.substr(at + marker.size()));
  std::string line, table;
  bool inside = false;
  std::getline(in, line);  // the rest of the heading line
  while (std::getline(in, line)) {
    if (line.starts_with("#")) break;  // the next heading: no table here
    if (line.starts_with("|")) {
      inside = true;
      table += line + "\n";
    } else if (inside) {
      break;
    }
  }
  return table;
}

}  // namespace hybridnav::test
