#pragma once
// Reading a whole file in the tests (every test program has tests/ on its include path).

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

}  // namespace hybridnav::test
