#include "cli/commands.hpp"
#include "cli/run_pictures.hpp"
#include "render/png_file.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

namespace hybridnav::cli {

namespace {

struct RenderOptions {
  std::string run_dir;
  std::vector<double> at;
  bool overview{false};
  double fps{0.0};
  std::string size;
  std::string out;
  double trail_s{-1.0};
  bool no_collision_circles{false};
  bool no_links{false};
  bool quiet{false};
  std::vector<std::string> compare;
};

// Panels side by side, left to right, on one canvas (all of the same size).
render::Image side_by_side(const std::vector<render::Image>& panels) {
  const int w = panels.front().width, h = panels.front().height;
  render::Image out = render::Image::filled({w * static_cast<int>(panels.size()), h}, 255, 255, 255);
  for (std::size_t k = 0; k < panels.size(); ++k) {
    for (int y = 0; y < h; ++y) {
      std::copy(panels[k].pixel(0, y), panels[k].pixel(0, y) + 4 * w, out.pixel(static_cast<int>(k) * w, y));
    }
  }
  return out;
}


// A path for a shell command line: quoted when it holds anything but safe characters.
std::string shell_word(const std::string& s) {
  const bool safe = !s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"
                                                      "_-./%+=:,@") == std::string::npos;
  if (safe) return s;
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::string join_times(const std::vector<double>& times) {
  std::ostringstream s;
  for (std::size_t i = 0; i < times.size(); ++i) s << (i ? ", " : "") << times[i];
  return s.str();
}

}  // namespace

CommandRunner add_render_command(CLI::App& app) {
  auto opts = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Draw Robotarium-style pictures of a run folder (written by `hybridnav run`). Without options:\n"
      "the snapshots at the scenario's snapshot times, RUN_DIR/snapshots/t_010.00.png, ... Exits 0 when\n"
      "everything was written, 1 when drawing or writing failed, 2 for invalid input.");
  cmd->add_option("RUN_DIR", opts->run_dir, "run folder (scenario.yaml, trajectory.csv)")->required()->type_name("DIR");
  cmd->add_option("--at", opts->at, "snapshots at these times instead (s; repeatable: --at 5 12.5)")
      ->expected(1, CLI::detail::expected_max_vector_size)
      ->type_name("T");
  cmd->add_flag("--overview", opts->overview,
                "the whole run in one figure: paths, start poses as ghosts, end poses (RUN_DIR/overview.png)");
  CLI::Option* frames =
      cmd->add_option("--frames", opts->fps, "video frames at FPS frames per second (RUN_DIR/frames/000000.png, ...)")
          ->type_name("FPS");
  cmd->add_option("--size", opts->size, "image size WxH in px (default: the scenario's snapshots size, 1280x800)")
      ->type_name("WxH");
  cmd->add_option("--out", opts->out, "write the pictures here instead of RUN_DIR")->type_name("DIR");
  cmd->add_option("--trail", opts->trail_s, "trail length behind each robot (s; 0: the whole path; default: the scenario's)")
      ->check(CLI::NonNegativeNumber)
      ->type_name("S");
  cmd->add_flag("--no-collision-circles", opts->no_collision_circles, "do not draw the collision radius around P");
  cmd->add_flag("--no-links", opts->no_links, "do not draw the formation links");
  cmd->add_flag("--quiet", opts->quiet, "print nothing but errors");
  cmd->add_option("--compare", opts->compare,
                  "further runs (e.g. the same scenario with other controllers): their overviews beside RUN_DIR's, one "
                  "panel each, captioned with the controller (OUT/overview_compare.png)")
      ->expected(1, CLI::detail::expected_max_vector_size)
      ->type_name("DIR");

  return [opts, frames]() {
    const auto start = std::chrono::steady_clock::now();
    const std::string prefix = "hybridnav render: ";
    const bool want_frames = frames->count() > 0;
    std::unique_ptr<RunPictures> pictures;
    std::vector<std::unique_ptr<RunPictures>> compared;
    std::vector<double> times;
    std::filesystem::path out;
    render::ImageSize size;
    try {
      // What can be drawn, checked before anything is read or written: the frame's margins need
      // kMinDrawableSide px, and an image beyond kMaxDrawablePixels does not fit in memory with
      // its multisampled buffers.
      constexpr int kMinDrawableSide = 33;  // 2 x the 16 px margin + 1
      constexpr long long kMaxDrawablePixels = 40'000'000;
      const auto check_drawable = [&](render::ImageSize sz) {
        if (sz.width < kMinDrawableSide || sz.height < kMinDrawableSide ||
            static_cast<long long>(sz.width) * sz.height > kMaxDrawablePixels) {
          throw PictureInputError("cannot draw a " + std::to_string(sz.width) + "x" + std::to_string(sz.height) +
                                  " px picture: each side must be at least " + std::to_string(kMinDrawableSide) +
                                  " px and the picture at most " + std::to_string(kMaxDrawablePixels / 1'000'000) +
                                  " million px");
        }
      };
      if (!opts->size.empty()) {
        size = parse_image_size(opts->size);
        check_drawable(size);
      }
      RunLog log = read_run_log(opts->run_dir);
      for (const auto& note : log.notes) std::cerr << prefix << "note: " << note << "\n";
      if (opts->size.empty()) {
        size = {log.scenario.snapshots.width_px, log.scenario.snapshots.height_px};
        check_drawable(size);
      }
      bool overview = opts->overview;
      if (!opts->at.empty()) {
        for (double t : opts->at) times.push_back(log.checked_time(t));
      } else if (!opts->overview && !want_frames) {
        std::vector<double> skipped;
        for (double t : log.scenario.snapshots.times_s) (log.covers(t) ? times : skipped).push_back(t);
        if (!skipped.empty() && !opts->quiet) {
          std::cerr << prefix << "note: the run ends at " << log.end_s() << " s; snapshot time(s) " << join_times(skipped)
                    << " s left out\n";
        }
        if (times.empty()) {
          if (!opts->quiet) std::cerr << prefix << "note: no snapshot times within the run: drawing the overview\n";
          overview = true;
        }
      }
      opts->overview = overview;
      if (want_frames) video_times(log, opts->fps);  // checks the frame rate
      out = opts->out.empty() ? std::filesystem::path(opts->run_dir) : std::filesystem::path(opts->out);
      prepare_output_folder(out);
      PictureStyle style;
      style.collision_circles = !opts->no_collision_circles;
      style.formation_links = !opts->no_links;
      style.trail_s = opts->trail_s;
      pictures = std::make_unique<RunPictures>(std::move(log), style);
      for (const auto& dir : opts->compare) compared.push_back(std::make_unique<RunPictures>(read_run_log(dir), style));
    } catch (const PictureInputError& e) {
      std::cerr << prefix << e.what() << "\n";
      return static_cast<int>(kInvalidInput);
    }

    std::unique_ptr<render::FrameRenderer> renderer;
    try {
      renderer = std::make_unique<render::FrameRenderer>(size);
    } catch (const std::invalid_argument& e) {
      std::cerr << prefix << e.what() << "\n";
      return static_cast<int>(kInvalidInput);
    } catch (const std::exception& e) {
      std::cerr << prefix << "cannot start the renderer: " << e.what() << "\n";
      return static_cast<int>(kFailure);
    }

    bool progress_open = false;  // a progress line without its newline is on stderr
    try {
      if (!times.empty()) {
        for (const auto& path : write_snapshots(*pictures, *renderer, times, out)) {
          if (!opts->quiet) std::cout << "wrote " << path.string() << "\n";
        }
      }
      if (opts->overview) {
        const auto path = write_overview(*pictures, *renderer, out);
        if (!opts->quiet) std::cout << "wrote " << path.string() << "\n";
      }
      if (!compared.empty()) {
        std::vector<render::Image> panels{renderer->render(pictures->overview())};
        for (const auto& c : compared) panels.push_back(renderer->render(c->overview()));
        const auto path = out / "overview_compare.png";
        render::write_png(path.string(), side_by_side(panels));
        if (!opts->quiet) std::cout << "wrote " << path.string() << "\n";
      }
      if (want_frames) {
        const bool show_progress = !opts->quiet && isatty(STDERR_FILENO);
        auto last = std::chrono::steady_clock::now();
        const FrameProgress progress = [&](std::size_t done, std::size_t total) {
          if (!show_progress) return;
          if (done == 1) std::cout.flush();
          const auto now = std::chrono::steady_clock::now();
          if (done != total && now - last < std::chrono::milliseconds(200)) return;
          last = now;
          std::fprintf(stderr, "\r%sframe %zu/%zu (%.0f %%)", prefix.c_str(), done, total,
                       100.0 * static_cast<double>(done) / static_cast<double>(total));
          progress_open = done != total;
          if (done == total) std::fputc('\n', stderr);
          std::fflush(stderr);
        };
        const std::size_t count = write_frames(*pictures, *renderer, opts->fps, out, progress);
        if (!opts->quiet) {
          const std::filesystem::path frames_dir = out / "frames";
          std::cout << "wrote " << count << " frames: " << (frames_dir / frame_file_name(0)).string() << " .. "
                    << (frames_dir / frame_file_name(count - 1)).string() << "\n";
          std::ostringstream rate;
          rate << opts->fps;
          const bool odd = size.width % 2 != 0 || size.height % 2 != 0;
          std::cout << "make the video with:\n  ffmpeg -framerate " << rate.str() << " -i "
                    << shell_word((frames_dir / "%06d.png").string()) << " -c:v libx264 -pix_fmt yuv420p "
                    << (odd ? "-vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' " : "") << shell_word((out / "video.mp4").string())
                    << "\n";
        }
      }
    } catch (const PictureInputError& e) {
      std::cout.flush();
      if (progress_open) std::cerr << "\n";
      std::cerr << prefix << e.what() << "\n";
      return static_cast<int>(kInvalidInput);
    } catch (const std::exception& e) {
      std::cout.flush();
      if (progress_open) std::cerr << "\n";
      std::cerr << prefix << e.what() << "\n";
      return static_cast<int>(kFailure);
    }
    std::cout.flush();
    if (!opts->quiet) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr, "%sdone in %.1f s\n", prefix.c_str(), wall);
    }
    return static_cast<int>(kOk);
  };
}

}  // namespace hybridnav::cli
