#include "common/folder_lock.hpp"

#include "common/file_output.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <string>

namespace hybridnav::common {

namespace fs = std::filesystem;

fs::path FolderLock::lock_file(const fs::path& folder) {
  fs::path f = folder.lexically_normal();
  if (!f.has_filename()) f = f.parent_path();  // "runs/e2/" names e2
  const fs::path parent = f.parent_path().empty() ? fs::path(".") : f.parent_path();
  return parent / ("." + f.filename().string() + ".lock");
}

FolderLock::FolderLock(const fs::path& folder) : file_(lock_file(folder)) {
  // The holder removes the file before it lets go, so a lock taken on a file that is no longer
  // at the path (or is another file now) is worthless: try again.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0) throw OutputError("create the lock file", file_, errno);
    int r = 0;
    do {
      r = ::flock(fd, LOCK_EX | LOCK_NB);
    } while (r != 0 && errno == EINTR);
    if (r != 0) {
      const int e = errno;
      std::string owner;
      char text[32] = {};
      const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
      ::close(fd);
      if (e != EWOULDBLOCK) throw OutputError("lock", file_, e);
      if (n > 0) owner = std::string(text, static_cast<std::size_t>(n));
      while (!owner.empty() && (owner.back() == '\n' || owner.back() == ' ')) owner.pop_back();
      throw FolderBusy(folder.string() + " is in use by " +
                       (owner.empty() ? std::string("another process") : "PID " + owner) +
                       " (another hybridnav writing there; wait for it to finish or choose another folder)");
    }
    struct stat held {
    }, now{};
    if (::fstat(fd, &held) == 0 && ::lstat(file_.c_str(), &now) == 0 && held.st_ino == now.st_ino &&
        held.st_dev == now.st_dev) {
      const std::string pid = std::to_string(::getpid()) + "\n";
      if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
        const int e = errno;
        ::unlink(file_.c_str());
        ::close(fd);
        throw OutputError("write the lock file", file_, e);
      }
      fd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw OutputError("lock", file_, EAGAIN);
}

FolderLock::FolderLock(FolderLock&& other) noexcept : fd_(other.fd_), file_(std::move(other.file_)) { other.fd_ = -1; }

FolderLock& FolderLock::operator=(FolderLock&& other) noexcept {
  if (this != &other) {
    release();
    fd_ = other.fd_;
    file_ = std::move(other.file_);
    other.fd_ = -1;
  }
  return *this;
}

FolderLock::~FolderLock() { release(); }

void FolderLock::release() noexcept {
  if (fd_ < 0) return;
  ::unlink(file_.c_str());
  ::close(fd_);
  fd_ = -1;
}

}  // namespace hybridnav::common
