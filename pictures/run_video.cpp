#include "pictures/run_video.hpp"

#include "common/number_text.hpp"

#include <unistd.h>

#include <sys/wait.h>
#include <array>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <future>
#include <sstream>

namespace hybridnav::pictures {

namespace fs = std::filesystem;
namespace r = hybridnav::render;

namespace {

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::string number(double v) { return common::shortest_text(v); }

// SIGPIPE ignored while writing into ffmpeg (a failed write is reported instead), restored after.
class IgnoreSigpipe {
 public:
  IgnoreSigpipe() { previous_ = std::signal(SIGPIPE, SIG_IGN); }
  ~IgnoreSigpipe() { std::signal(SIGPIPE, previous_); }
  IgnoreSigpipe(const IgnoreSigpipe&) = delete;
  IgnoreSigpipe& operator=(const IgnoreSigpipe&) = delete;

 private:
  void (*previous_)(int);
};

}  // namespace

std::vector<double> video_frame_times(const engine::RunFolderContents& log, double fps, double speed) {
  if (!std::isfinite(fps) || !(fps > 0.0) || fps > 120.0) {
    throw PictureInputError("invalid video frame rate " + number(fps) + ": it must be in (0, 120] frames per second");
  }
  if (!std::isfinite(speed) || !(speed > 0.0) || speed > 10000.0) {
    throw PictureInputError("invalid --speed " + number(speed) +
                            ": it must be in (0, 10000] (simulated seconds per video second)");
  }
  const double step = speed / fps;
  const double span = log.end_s() - log.start_s();
  const auto count = static_cast<std::size_t>(std::floor(span / step + 1e-9));
  std::vector<double> times;
  times.reserve(count + 1);
  for (std::size_t k = 0; k <= count; ++k)
    times.push_back(std::min(log.end_s(), log.start_s() + static_cast<double>(k) * step));
  return times;
}

std::string find_program(const std::string& name) {
  if (name.find('/') != std::string::npos) return ::access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::string candidate = dir + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0 && fs::is_regular_file(candidate)) return candidate;
  }
  return "";
}

std::size_t write_video(const RunPictures& pictures, r::FrameRenderer& renderer, const VideoSettings& v,
                        const FrameProgress& progress) {
  const std::vector<double> times = video_frame_times(pictures.log(), v.fps, v.speed);
  const std::string ffmpeg = find_program(v.ffmpeg);
  if (ffmpeg.empty()) {
    throw PictureInputError("cannot make the video: " + v.ffmpeg +
                            " is not installed (Debian: apt-get install ffmpeg, or scripts/install-deps.sh); "
                            "--frames FPS writes the frames as PNG files instead");
  }
  const fs::path parent = v.file.has_parent_path() ? v.file.parent_path() : fs::path(".");
  prepare_output_folder(parent);
  const r::ImageSize size = renderer.size();
  // H.264 in yuv420p needs even sides: pad odd ones with a white column or row.
  const bool odd = size.width % 2 != 0 || size.height % 2 != 0;
  std::string command = quoted(ffmpeg) + " -hide_banner -loglevel error -nostdin -y -f rawvideo -pix_fmt rgba -s " +
                        std::to_string(size.width) + "x" + std::to_string(size.height) + " -framerate " +
                        number(v.fps) + " -i - ";
  if (v.gif) {
    command += "-vf 'split[a][b];[a]palettegen=stats_mode=full[p];[b][p]paletteuse=dither=none' -loop 0 ";
  } else {
    if (odd) command += "-vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2:color=white' ";
    command += "-c:v libx264 -preset veryfast -crf 20 -pix_fmt yuv420p -movflags +faststart ";
  }
  command += "-fflags +bitexact -flags:v +bitexact -map_metadata -1 " + quoted(v.file.string());

  std::fflush(stdout);
  std::fflush(stderr);
  FILE* pipe = ::popen(command.c_str(), "w");
  if (pipe == nullptr) throw std::runtime_error("cannot start " + ffmpeg + ": " + std::strerror(errno));
  IgnoreSigpipe guard;
  std::array<r::Image, 2> images;
  std::future<bool> pending;
  bool ok = true;
  try {
    for (std::size_t k = 0; k < times.size() && ok; ++k) {
      r::Image& image = images[k % 2];
      renderer.render_into(pictures.snapshot(times[k]), image);
      if (pending.valid()) ok = pending.get();
      if (!ok) break;
      if (progress && k > 0) progress(k, times.size());
      pending = std::async(std::launch::async, [&image, pipe]() {
        const std::size_t bytes = image.rgba.size();
        return std::fwrite(image.rgba.data(), 1, bytes, pipe) == bytes;
      });
    }
    if (pending.valid()) ok = pending.get() && ok;
  } catch (...) {
    if (pending.valid()) pending.wait();
    ::pclose(pipe);
    throw;
  }
  const int status = ::pclose(pipe);
  if (!ok || status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error(
        "ffmpeg failed to write " + v.file.string() +
        (status != -1 && WIFEXITED(status) ? " (exit code " + std::to_string(WEXITSTATUS(status)) + ")" : "") +
        "; its messages are above");
  }
  if (progress) progress(times.size(), times.size());
  return times.size();
}

}  // namespace hybridnav::pictures
