#include "common/file_output.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <functional>
#include <thread>

namespace hybridnav::common {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kBufferBytes = 1 << 16;

std::string describe(const std::string& operation, const fs::path& path, int error_number) {
  return "cannot " + operation + " " + path.string() + ": " + std::strerror(error_number) + " (" +
         errno_name(error_number) + ")";
}

}  // namespace

OutputError::OutputError(const std::string& operation, const fs::path& path, int error_number)
    : std::runtime_error(describe(operation, path, error_number)), path_(path), error_number_(error_number) {}

bool is_storage_failure(int error_number) {
  return error_number == ENOSPC || error_number == EDQUOT || error_number == EIO || error_number == EFBIG;
}

std::string errno_name(int error_number) {
  switch (error_number) {
    case ENOSPC:
      return "ENOSPC";
    case EDQUOT:
      return "EDQUOT";
    case EIO:
      return "EIO";
    case EROFS:
      return "EROFS";
    case EACCES:
      return "EACCES";
    case EPERM:
      return "EPERM";
    case EEXIST:
      return "EEXIST";
    case ENOTEMPTY:
      return "ENOTEMPTY";
    case ENOENT:
      return "ENOENT";
    case ENOTDIR:
      return "ENOTDIR";
    case EISDIR:
      return "EISDIR";
    case EFBIG:
      return "EFBIG";
    case ENXIO:
      return "ENXIO";
    case EXDEV:
      return "EXDEV";
    case ENAMETOOLONG:
      return "ENAMETOOLONG";
    case EMFILE:
      return "EMFILE";
    case EINVAL:
      return "EINVAL";
    default:
      return "errno " + std::to_string(error_number);
  }
}

OutputFile::OutputFile(const fs::path& path) : path_(path) {
  do {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NONBLOCK, 0644);
  } while (fd_ < 0 && errno == EINTR);
  if (fd_ < 0) throw OutputError("write", path, errno);
  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    const int e = errno;
    discard();
    throw OutputError("write", path, e);
  }
  if (!S_ISREG(st.st_mode)) {
    discard();
    throw std::runtime_error("cannot write " + path.string() + ": not a regular file");
  }
  buffer_.reserve(kBufferBytes);
}

OutputFile::OutputFile(OutputFile&& other) noexcept
    : fd_(other.fd_), path_(std::move(other.path_)), buffer_(std::move(other.buffer_)) {
  other.fd_ = -1;
}

OutputFile& OutputFile::operator=(OutputFile&& other) noexcept {
  if (this != &other) {
    discard();
    fd_ = other.fd_;
    path_ = std::move(other.path_);
    buffer_ = std::move(other.buffer_);
    other.fd_ = -1;
  }
  return *this;
}

OutputFile::~OutputFile() { discard(); }

void OutputFile::discard() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  buffer_.clear();
}

void OutputFile::write(std::string_view bytes) {
  if (fd_ < 0) throw std::logic_error("OutputFile::write on a closed file " + path_.string());
  if (buffer_.size() + bytes.size() > kBufferBytes) {
    flush();
    if (bytes.size() >= kBufferBytes) {
      write_out(bytes);
      return;
    }
  }
  buffer_.append(bytes);
}

void OutputFile::write_out(std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      discard();
      throw OutputError("write", path_, e);
    }
    if (n == 0) {  // write(2) wrote nothing and said no error: treat as a full device
      discard();
      throw OutputError("write", path_, ENOSPC);
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
}

void OutputFile::flush() {
  if (fd_ < 0 || buffer_.empty()) return;
  std::string pending;
  pending.swap(buffer_);
  write_out(pending);
  pending.clear();
  buffer_.swap(pending);  // keep the capacity
}

void OutputFile::close(bool sync) {
  if (fd_ < 0) return;
  flush();
  if (sync && ::fsync(fd_) != 0) {
    const int e = errno;
    discard();
    throw OutputError("sync", path_, e);
  }
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0 && errno != EINTR) throw OutputError("close", path_, errno);
}

void sync_folder(const fs::path& dir) {
  const fs::path d = dir.empty() ? fs::path(".") : dir;
  const int fd = ::open(d.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw OutputError("open the folder", d, errno);
  const int r = ::fsync(fd);
  const int e = errno;
  ::close(fd);
  // Some file systems cannot sync a folder (EINVAL): nothing more can be done there.
  if (r != 0 && e != EINVAL && e != EROFS) throw OutputError("sync the folder", d, e);
}

void rename_file(const fs::path& from, const fs::path& to) {
  if (::rename(from.c_str(), to.c_str()) != 0) {
    throw OutputError("rename " + from.string() + " to", to, errno);
  }
}

void rename_without_replacing(const fs::path& from, const fs::path& to) {
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) == 0) return;
  int e = errno;
  if (e == EINVAL || e == ENOSYS) {
    // A file system without RENAME_NOREPLACE: a hard link refuses an existing target for files;
    // for folders check, then rename (the callers hold the folder's lock).
    struct stat st {};
    if (::lstat(to.c_str(), &st) == 0) {
      e = EEXIST;
    } else if (::rename(from.c_str(), to.c_str()) == 0) {
      return;
    } else {
      e = errno;
    }
  }
  throw OutputError("rename " + from.string() + " to", to, e);
}

void write_file_atomically(const fs::path& path, std::string_view content) {
  // A temporary name unique to this process and thread, so that concurrent writers (shards of a
  // campaign sharing a folder, worker threads) never write into each other's temporary file.
  const std::size_t thread = std::hash<std::thread::id>{}(std::this_thread::get_id());
  const fs::path tmp = path.string() + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(thread);
  try {
    OutputFile out(tmp);
    out.write(content);
    out.close();
    rename_file(tmp, path);
  } catch (const OutputError& e) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw OutputError("write", path, e.error_number());  // the file the caller named, not the temporary
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
}

}  // namespace hybridnav::common
