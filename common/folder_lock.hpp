#pragma once
// One writer at a time: an advisory lock (flock) that a hybridnav process holds on a folder it
// writes (a run's --out, one campaign run), so that a second writer is told who has it.

#include <filesystem>
#include <stdexcept>
#include <string>

namespace hybridnav::common {

/// Another process holds the lock; what() reads "PATH is in use by PID n (...)".
class FolderBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The lock on a folder, held while the object lives. The lock file is PARENT/.NAME.lock (the
/// folder itself may not exist yet); it holds the owner's PID and is removed on release. Locks
/// are per open file, so two FolderLocks of one process on one folder exclude each other too.
class FolderLock {
 public:
  FolderLock() = default;
  /// Takes the lock on folder or throws FolderBusy (held by another) or OutputError (cannot
  /// create the lock file). Never waits.
  explicit FolderLock(const std::filesystem::path& folder);
  FolderLock(FolderLock&& other) noexcept;
  FolderLock& operator=(FolderLock&& other) noexcept;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();

  bool held() const { return fd_ >= 0; }
  /// The lock file of folder: PARENT/.NAME.lock.
  static std::filesystem::path lock_file(const std::filesystem::path& folder);
  /// Lets the lock go (removes the lock file first).
  void release() noexcept;

 private:
  int fd_{-1};
  std::filesystem::path file_;
};

}  // namespace hybridnav::common
