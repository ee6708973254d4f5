#include "view/served_folder.hpp"

#include <algorithm>
#include <cctype>

namespace hybridnav::view {

namespace fs = std::filesystem;

bool refused_target(std::string_view raw) {
  if (raw.find("..") != std::string_view::npos) return true;
  if (raw.find('\\') != std::string_view::npos || raw.find('\0') != std::string_view::npos) return true;
  for (std::size_t i = 0; i + 2 < raw.size(); ++i) {
    if (raw[i] != '%') continue;
    const char a = raw[i + 1];
    const char b = static_cast<char>(std::tolower(static_cast<unsigned char>(raw[i + 2])));
    if ((a == '2' && (b == 'e' || b == 'f')) || (a == '5' && b == 'c') || (a == '0' && b == '0')) return true;
  }
  return false;
}

std::optional<fs::path> served_file(const fs::path& root, std::string_view relative) {
  if (relative.empty() || relative.front() == '/') return std::nullopt;
  if (relative.find('\\') != std::string_view::npos || relative.find('\0') != std::string_view::npos)
    return std::nullopt;
  fs::path rel;
  std::size_t start = 0;
  while (start <= relative.size()) {
    const std::size_t end = std::min(relative.find('/', start), relative.size());
    const std::string_view part = relative.substr(start, end - start);
    if (part.empty() || part == "." || part == "..") return std::nullopt;
    rel /= std::string(part);
    start = end + 1;
  }
  std::error_code ec;
  const fs::path base = fs::canonical(root, ec);
  if (ec) return std::nullopt;
  const fs::path file = fs::canonical(base / rel, ec);
  if (ec || !fs::is_regular_file(file, ec)) return std::nullopt;
  // Inside base: every component of base is a prefix of file's.
  auto b = base.begin();
  auto f = file.begin();
  for (; b != base.end(); ++b, ++f) {
    if (f == file.end() || *b != *f) return std::nullopt;
  }
  if (f == file.end()) return std::nullopt;
  return file;
}

}  // namespace hybridnav::view
