// A test-only LD_PRELOAD library that makes the n-th file-system change of a process fail, so
// that tests can sweep a failure over every write of a real `hybridnav` run without a full disk.
// Counted, in one sequence: write(2) to a regular file, fsync/fdatasync, rename/renameat2,
// mkdir, and open/openat with O_CREAT, each only under HYBRIDNAV_FAULT_DIR (a path prefix).
//   HYBRIDNAV_FAULT_DIR=/abs/dir        only paths below it count (required)
//   HYBRIDNAV_FAULT_AT=n                the n-th counted call fails (1-based; absent: none fails)
//   HYBRIDNAV_FAULT_ERRNO=ENOSPC|EIO|EDQUOT   its errno (default ENOSPC)
//   HYBRIDNAV_FAULT_COUNT_FILE=path     at exit, the number of counted calls is written there
// Nothing of this is linked into hybridnav itself.

#include <dlfcn.h>
#include <fcntl.h>
#include <limits.h>
#include <stdarg.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

std::atomic<long> g_count{0};

struct Settings {
  std::string dir;
  long fail_at{-1};
  int error{ENOSPC};
  std::string count_file;
  Settings() {
    if (const char* d = std::getenv("HYBRIDNAV_FAULT_DIR")) dir = d;
    if (const char* a = std::getenv("HYBRIDNAV_FAULT_AT")) fail_at = std::atol(a);
    if (const char* e = std::getenv("HYBRIDNAV_FAULT_ERRNO")) {
      if (std::strcmp(e, "EIO") == 0) error = EIO;
      if (std::strcmp(e, "EDQUOT") == 0) error = EDQUOT;
    }
    if (const char* c = std::getenv("HYBRIDNAV_FAULT_COUNT_FILE")) count_file = c;
  }
};

// Never destroyed: write_count runs after the static destructors.
const Settings& settings() {
  static const Settings* s = new Settings;
  return *s;
}

template <class F>
F real(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
}

bool under_dir(const char* path) {
  const std::string& dir = settings().dir;
  if (dir.empty() || path == nullptr) return false;
  char resolved[PATH_MAX];
  std::string p = path;
  if (p.empty() || p[0] != '/') {
    if (getcwd(resolved, sizeof resolved) == nullptr) return false;
    p = std::string(resolved) + "/" + p;
  }
  return p.compare(0, dir.size(), dir) == 0;
}

bool fd_under_dir(int fd) {
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return false;
  char link[64];
  std::snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  char target[PATH_MAX];
  const ssize_t n = readlink(link, target, sizeof target - 1);
  if (n <= 0) return false;
  target[n] = '\0';
  return under_dir(target);
}

// Counts one call; true when this one is to fail (errno is set).
bool fails_now() {
  const long n = g_count.fetch_add(1) + 1;
  if (n == settings().fail_at) {
    errno = settings().error;
    return true;
  }
  return false;
}

__attribute__((destructor)) void write_count() {
  const std::string& f = settings().count_file;
  if (f.empty()) return;
  if (FILE* out = std::fopen(f.c_str(), "w")) {
    std::fprintf(out, "%ld\n", g_count.load());
    std::fclose(out);
  }
}

// open and open64: a created file counts.
}  // namespace

namespace {

template <class Open>
int counted_open(Open next, const char* path, int flags, va_list args) {
  mode_t mode = 0;
  if (flags & O_CREAT) {
    mode = static_cast<mode_t>(va_arg(args, int));
    if (under_dir(path) && fails_now()) return -1;
  }
  return next(path, flags, mode);
}

}  // namespace

extern "C" {

ssize_t write(int fd, const void* buf, size_t count) {
  static auto next = real<ssize_t (*)(int, const void*, size_t)>("write");
  if (fd_under_dir(fd) && fails_now()) return -1;
  return next(fd, buf, count);
}

int fsync(int fd) {
  static auto next = real<int (*)(int)>("fsync");
  if (fd_under_dir(fd) && fails_now()) return -1;
  return next(fd);
}

int fdatasync(int fd) {
  static auto next = real<int (*)(int)>("fdatasync");
  if (fd_under_dir(fd) && fails_now()) return -1;
  return next(fd);
}

int rename(const char* from, const char* to) {
  static auto next = real<int (*)(const char*, const char*)>("rename");
  if (under_dir(to) && fails_now()) return -1;
  return next(from, to);
}

int renameat2(int olddirfd, const char* from, int newdirfd, const char* to, unsigned int flags) {
  static auto next = real<int (*)(int, const char*, int, const char*, unsigned int)>("renameat2");
  if (under_dir(to) && fails_now()) return -1;
  return next(olddirfd, from, newdirfd, to, flags);
}

int mkdir(const char* path, mode_t mode) {
  static auto next = real<int (*)(const char*, mode_t)>("mkdir");
  if (under_dir(path) && fails_now()) return -1;
  return next(path, mode);
}

int open(const char* path, int flags, ...) {
  static auto next = real<int (*)(const char*, int, ...)>("open");
  va_list args;
  va_start(args, flags);
  const int fd = counted_open(next, path, flags, args);
  va_end(args);
  return fd;
}

int open64(const char* path, int flags, ...) {
  static auto next = real<int (*)(const char*, int, ...)>("open64");
  va_list args;
  va_start(args, flags);
  const int fd = counted_open(next, path, flags, args);
  va_end(args);
  return fd;
}

}  // extern "C"
