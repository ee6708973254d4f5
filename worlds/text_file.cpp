#include "worlds/text_file.hpp"

#include <fstream>
#include <system_error>
#include <vector>

namespace hybridnav::worlds {

std::string read_text_file(const std::filesystem::path& path, std::size_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw TextFileError(TextFileError::Kind::Folder, path, "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (!std::filesystem::exists(path, ec)) throw TextFileError(TextFileError::Kind::Missing, path, "there is no such file");
    throw TextFileError(TextFileError::Kind::Unreadable, path, "cannot open the file");
  }
  std::string text;
  std::vector<char> chunk(1 << 16);
  while (in && text.size() <= max_bytes) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw TextFileError(TextFileError::Kind::Unreadable, path, "cannot read the file");
  if (text.size() > max_bytes) {
    throw TextFileError(TextFileError::Kind::TooLong, path, "the file is longer than " + std::to_string(max_bytes) + " bytes");
  }
  return text;
}

}  // namespace hybridnav::worlds
