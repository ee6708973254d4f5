#pragma once
// Reading a whole file into memory, one way for the whole project (scenarios, run folders,
// campaign files): a folder, an unreadable file and a file over the cap each get their own message.

#include <cstddef>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>

namespace hybridnav::common {

/// A file that cannot be read whole; what() names the path and the reason.
class TextFileError : public std::runtime_error {
 public:
  enum class Kind { Folder, Missing, Unreadable, TooLong };
  /// reason without the path, e.g. "is a folder, not a file"; what() is "cannot read <path>: <reason>".
  TextFileError(Kind kind, const std::filesystem::path& path, const std::string& reason)
      : std::runtime_error("cannot read " + path.string() + ": " + reason), kind_(kind), reason_(reason) {}
  Kind kind() const { return kind_; }
  const std::string& reason() const { return reason_; }

 private:
  Kind kind_;
  std::string reason_;
};

/// The bytes of the file at path. Reads at most max_bytes (and one more to tell: a pipe or
/// /dev/zero has no size to ask) and throws TextFileError when the file is longer, is a folder, a
/// socket or a block device, or cannot be opened. A named pipe (FIFO) is read to its writer's end;
/// one with no writer is refused at once ("nothing written to it"), never waited for.
std::string read_text_file(const std::filesystem::path& path,
                           std::size_t max_bytes = std::numeric_limits<std::size_t>::max());

}  // namespace hybridnav::common
