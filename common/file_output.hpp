#pragma once
// Writing files so that nothing half-written is ever taken for a result: every write, fsync,
// close and rename is checked, and a failure names the file and the cause (ENOSPC, EDQUOT, EIO).

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace hybridnav::common {

/// A file or folder that could not be written, synced, renamed, created or removed. what() reads
/// "cannot OPERATION PATH: No space left on device (ENOSPC)".
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::string& operation, const std::filesystem::path& path, int error_number);
  const std::filesystem::path& path() const { return path_; }
  int error_number() const { return error_number_; }  ///< errno: ENOSPC, EDQUOT, EIO, ...

 private:
  std::filesystem::path path_;
  int error_number_;
};

/// Whether an errno is the storage failing (ENOSPC, EDQUOT, EIO, EFBIG) rather than a path that
/// cannot be used (ENOTDIR, EACCES, ...: the user's input).
bool is_storage_failure(int error_number);

/// errno's symbolic name ("ENOSPC", "EIO", ...), or its number for the rare ones.
std::string errno_name(int error_number);

/// A file written through write(2) with a buffer of its own; every error throws OutputError.
/// close() reports what the kernel says last (a full disk often shows only at fsync or close), so
/// a file counts as written only after close() returned.
class OutputFile {
 public:
  OutputFile() = default;
  /// Creates or truncates path (mode 0644, never following a FIFO's missing reader: O_NONBLOCK).
  explicit OutputFile(const std::filesystem::path& path);
  OutputFile(OutputFile&& other) noexcept;
  OutputFile& operator=(OutputFile&& other) noexcept;
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  /// Closes without reporting (an error is lost): call close() to know.
  ~OutputFile();

  bool is_open() const { return fd_ >= 0; }
  const std::filesystem::path& path() const { return path_; }
  /// Appends bytes (to the buffer; written out when it fills).
  void write(std::string_view bytes);
  /// Writes the buffer out to the kernel.
  void flush();
  /// Writes the buffer out, fsyncs (when sync) and closes. Throws OutputError.
  void close(bool sync = true);

 private:
  void write_out(std::string_view bytes);
  void discard() noexcept;
  int fd_{-1};
  std::filesystem::path path_;
  std::string buffer_;
};

/// Writes content to path whole or not at all: a temporary file in the same folder, written,
/// fsynced and closed, then renamed over path. On failure path is unchanged and the temporary
/// file removed; throws OutputError.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// fsyncs a folder, so that the entries created or renamed in it survive a crash.
void sync_folder(const std::filesystem::path& dir);

/// Renames from to to, refusing (OutputError with EEXIST or ENOTEMPTY) when to exists, even as an
/// empty folder: a folder that appeared meanwhile is never replaced.
void rename_without_replacing(const std::filesystem::path& from, const std::filesystem::path& to);

/// Renames from to to (replacing a file at to); throws OutputError.
void rename_file(const std::filesystem::path& from, const std::filesystem::path& to);

}  // namespace hybridnav::common
