#include "common/text_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>
#include <vector>

namespace hybridnav::common {

namespace {

// Closes the descriptor at the end of the scope.
struct FileDescriptor {
  int fd{-1};
  ~FileDescriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string read_text_file(const std::filesystem::path& path, std::size_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw TextFileError(TextFileError::Kind::Folder, path, "is a folder, not a file");
  // O_NONBLOCK: opening a named pipe nobody writes to must not wait for a writer forever.
  FileDescriptor file;
  do {
    file.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  } while (file.fd < 0 && errno == EINTR);
  if (file.fd < 0) {
    if (errno == ENOENT) throw TextFileError(TextFileError::Kind::Missing, path, "there is no such file");
    throw TextFileError(TextFileError::Kind::Unreadable, path,
                        std::string("cannot open the file: ") + std::strerror(errno));
  }
  struct stat st {};
  if (::fstat(file.fd, &st) != 0) throw TextFileError(TextFileError::Kind::Unreadable, path, "cannot open the file");
  const bool pipe = S_ISFIFO(st.st_mode);
  if (!S_ISREG(st.st_mode) && !pipe && !S_ISCHR(st.st_mode)) {
    throw TextFileError(TextFileError::Kind::Unreadable, path, "is not a regular file");
  }
  // Blocking reads from here: a pipe with a writer is read to its end; one without a writer
  // reads as empty at once.
  const int flags = ::fcntl(file.fd, F_GETFL);
  if (flags >= 0) ::fcntl(file.fd, F_SETFL, flags & ~O_NONBLOCK);
  std::string text;
  std::vector<char> chunk(1 << 16);
  while (text.size() <= max_bytes) {
    const ssize_t n = ::read(file.fd, chunk.data(), chunk.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw TextFileError(TextFileError::Kind::Unreadable, path,
                          std::string("cannot read the file: ") + std::strerror(errno));
    }
    if (n == 0) break;
    text.append(chunk.data(), static_cast<std::size_t>(n));
  }
  if (text.size() > max_bytes) {
    throw TextFileError(TextFileError::Kind::TooLong, path,
                        "the file is longer than " + std::to_string(max_bytes) + " bytes");
  }
  if (pipe && text.empty()) {
    throw TextFileError(TextFileError::Kind::Unreadable, path, "is a named pipe (FIFO) with nothing written to it");
  }
  return text;
}

}  // namespace hybridnav::common
