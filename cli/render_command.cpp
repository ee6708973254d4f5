#include "cli/commands.hpp"
#include "common/file_output.hpp"
#include "common/image_limits.hpp"
#include "engine/run_comparison.hpp"
#include "pictures/run_overlay.hpp"
#include "pictures/run_pictures.hpp"
#include "pictures/run_plots.hpp"
#include "pictures/run_video.hpp"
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
  std::vector<std::string> run_dirs;
  std::string run_dir;
  bool plots{false};
  std::string video;
  std::string gif;
  double video_fps{30.0};
  double speed{1.0};
  bool no_legend{false};
  bool crop{false};
  double scale{1.0};
  std::vector<double> at;
  bool overview{false};
  double fps{0.0};                        // the frames' rate: --fps (or the old --frames FPS)
  std::vector<std::string> frames_value;  // --frames' optional value (the old spelling --frames FPS)
  std::string size;
  std::string out;
  double trail_s{-1.0};
  bool no_collision_circles{false};
  bool no_links{false};
  bool quiet{false};
  std::vector<std::string> compare;
};

// Columns of the --compare grid for n panels: side by side up to two, then a near-square grid
// (3 and 4 in 2 x 2, 5 to 9 in 3 columns, ...), so that the picture grows in both directions.
int compare_columns(std::size_t n) {
  if (n <= 2) return static_cast<int>(n);
  int columns = 1;
  while (static_cast<std::size_t>(columns) * static_cast<std::size_t>(columns) < n) ++columns;
  return columns;
}

// The --compare picture's size (px) for n panels of panel size.
render::ImageSize compare_grid_size(render::ImageSize panel, std::size_t n) {
  const int columns = compare_columns(n);
  const int rows = static_cast<int>((n + static_cast<std::size_t>(columns) - 1) / static_cast<std::size_t>(columns));
  return {panel.width * columns, panel.height * rows};
}

// Panels in reading order on a grid (all of the same size), white where the last row is short.
render::Image panel_grid(const std::vector<render::Image>& panels) {
  const int w = panels.front().width, h = panels.front().height;
  const int columns = compare_columns(panels.size());
  render::Image out = render::Image::filled(compare_grid_size({w, h}, panels.size()), 255, 255, 255);
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const int x0 = static_cast<int>(k % static_cast<std::size_t>(columns)) * w;
    const int y0 = static_cast<int>(k / static_cast<std::size_t>(columns)) * h;
    for (int y = 0; y < h; ++y) {
      std::copy(panels[k].pixel(0, y), panels[k].pixel(0, y) + 4 * w, out.pixel(x0, y0 + y));
    }
  }
  return out;
}

// A path for a shell command line: quoted when it holds anything but safe characters.
std::string shell_word(const std::string& s) {
  const bool safe = !s.empty() && s.find_first_not_of(
                                      "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"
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

// Progress of a long sequence on stderr: a line rewritten in place every 0.2 s on a terminal, a
// line every 5 s (and the first and the last) otherwise, with the time left.
class Progress {
 public:
  Progress(std::string prefix, std::string what, bool quiet)
      : prefix_(std::move(prefix)),
        what_(std::move(what)),
        quiet_(quiet),
        tty_(isatty(STDERR_FILENO) != 0),
        start_(std::chrono::steady_clock::now()),
        last_(start_) {}
  bool open() const { return open_; }
  void operator()(std::size_t done, std::size_t total) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    const bool final = done == total;
    const auto every = tty_ ? std::chrono::milliseconds(200) : std::chrono::milliseconds(5000);
    if (!final && done != 1 && now - last_ < every) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double left = done > 0 ? elapsed * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
    std::cout.flush();
    std::fprintf(stderr, "%s%s%s %zu/%zu (%.0f %%), %.0f s elapsed%s", tty_ ? "\r" : "", prefix_.c_str(), what_.c_str(),
                 done, total, 100.0 * static_cast<double>(done) / static_cast<double>(total), elapsed,
                 final ? "" : (", about " + std::to_string(static_cast<long>(std::ceil(left))) + " s left").c_str());
    if (tty_ && !final) {
      std::fputs("   ", stderr);
      open_ = true;
    } else {
      std::fputc('\n', stderr);
      open_ = false;
    }
    std::fflush(stderr);
  }

 private:
  std::string prefix_, what_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_, last_;
  bool open_{false};
};

}  // namespace

CommandRunner add_render_command(CLI::App& app) {
  auto opts = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Draw Robotarium-style pictures of a run folder (written by `hybridnav run`). Without options:\n"
      "the snapshots at the scenario's snapshot times, RUN_DIR/snapshots/t_010.00.png, ... Exits 0 when\n"
      "everything was written, 1 when drawing failed, 2 for invalid input, 3 when a file could not be\n"
      "written (each picture is whole or absent).");
  cmd->add_option(
         "RUN_DIR", opts->run_dirs,
         "run folder (scenario.yaml, trajectory.csv, timeseries.csv); with --plots several runs share each plot")
      ->required()
      ->expected(1, CLI::detail::expected_max_vector_size)
      ->type_name("DIR");
  cmd->add_option("--at", opts->at, "snapshots at these times instead (s; repeatable: --at 5 12.5)")
      ->expected(1, CLI::detail::expected_max_vector_size)
      ->type_name("T");
  cmd->add_flag("--overview", opts->overview,
                "the whole run in one figure: paths, start poses as ghosts, end poses (RUN_DIR/overview.png)");
  CLI::Option* frames =
      cmd->add_option("--frames", opts->frames_value,
                      "video frames as PNG files (RUN_DIR/frames/000000.png, ...) at --fps frames per second "
                      "(default 30); the old spelling --frames FPS still works, with a notice")
          ->expected(0, 1)
          ->type_name("[FPS]");
  cmd->add_option("--size", opts->size, "image size WxH in px (default: the scenario's snapshots size, 1280x800)")
      ->type_name("WxH");
  cmd->add_option("--out", opts->out, "write the pictures here instead of RUN_DIR")->type_name("DIR");
  cmd->add_option("--trail", opts->trail_s,
                  "trail length behind each robot (s; 0: the whole path; default: the scenario's)")
      ->check(CLI::NonNegativeNumber)
      ->type_name("S");
  cmd->add_flag("--no-collision-circles", opts->no_collision_circles, "do not draw the collision radius around P");
  cmd->add_flag("--no-links", opts->no_links, "do not draw the formation links");
  cmd->add_flag("--plots", opts->plots,
                "plots of the run(s) over time into OUT/plots/: V (log axis, jumps), distances and thresholds, gains "
                "and chi, wheel speeds, saturation, slip, the baselines' safety filter");
  cmd->add_option("--video", opts->video,
                  "an MP4 video (H.264 through ffmpeg) of the run at --fps, --speed times real time")
      ->type_name("FILE");
  cmd->add_option("--gif", opts->gif, "an animated GIF (through ffmpeg) like --video")->type_name("FILE");
  cmd->add_option("--fps", opts->video_fps, "frame rate of --frames, --video and --gif (default 30)")->type_name("FPS");
  cmd->add_option("--speed", opts->speed,
                  "simulated seconds per video second (default 1; 10 makes a 400 s run a 40 s clip)")
      ->type_name("X");
  cmd->add_flag("--no-legend", opts->no_legend,
                "pictures without the legend band (caption in the corner, no scale bar)");
  cmd->add_flag("--crop", opts->crop, "show the robots' extent over the run instead of the whole arena");
  cmd->add_option("--scale", opts->scale,
                  "line widths, markers and text times this (0.25..8; e.g. 2 for --size 2560x1600)")
      ->check(CLI::Range(0.25, 8.0))
      ->type_name("X");
  cmd->add_flag("--quiet", opts->quiet, "print nothing but errors");
  cmd->add_option("--compare", opts->compare,
                  "further runs (e.g. the same scenario with other controllers): their overviews beside RUN_DIR's, one "
                  "panel each, captioned with the controller, side by side for two runs and on a near-square grid for "
                  "more (OUT/overview_compare.png)")
      ->expected(1, CLI::detail::expected_max_vector_size)
      ->type_name("DIR");

  return [opts, frames]() {
    const auto start = std::chrono::steady_clock::now();
    const std::string prefix = "hybridnav render: ";
    // The user's input was wrong (the run folder, a time, a size): say so, exit code 2.
    const auto input_error = [&prefix](const std::exception& e) {
      std::cout.flush();
      std::cerr << prefix << e.what() << "\n";
      return static_cast<int>(kInvalidInput);
    };
    const bool want_frames = frames->count() > 0;
    opts->fps = opts->video_fps;
    if (want_frames && !opts->frames_value.empty() && !opts->frames_value.front().empty()) {
      const std::string& v = opts->frames_value.front();
      char* end = nullptr;
      const double rate = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0') {
        std::cerr << prefix << "--frames takes no value now (the rate is --fps); '" << v << "' is not a frame rate\n";
        return static_cast<int>(kInvalidInput);
      }
      opts->fps = rate;
      std::cerr << prefix << "notice: --frames " << v << " is the old spelling of --frames --fps " << v
                << " (--frames FPS will go away)\n";
    }
    opts->run_dir = opts->run_dirs.front();
    const bool want_video = !opts->video.empty() || !opts->gif.empty();
    if (opts->run_dirs.size() > 1 && !opts->plots) {
      std::cerr << prefix << "several run folders are drawn together only with --plots (use --compare for overviews)\n";
      return static_cast<int>(kInvalidInput);
    }
    std::unique_ptr<pictures::RunPictures> pictures;
    std::vector<std::unique_ptr<pictures::RunPictures>> compared;
    std::vector<pictures::RunSeries> series;  // --plots
    std::vector<double> times;
    std::filesystem::path out;
    render::ImageSize size;
    try {
      // What can be drawn, checked before anything is read or written: the frame's margins need
      // kMinDrawableSide px, and an image beyond kMaxDrawablePixels does not fit in memory with
      // its multisampled buffers.
      constexpr int kMinDrawableSide = common::kMinFrameSidePx;
      constexpr long long kMaxDrawablePixels = common::kMaxImagePixels;
      const auto check_drawable = [&](render::ImageSize sz) {
        if (!common::frame_size_fits(sz.width, sz.height)) {
          throw pictures::PictureInputError("cannot draw a " + std::to_string(sz.width) + "x" +
                                            std::to_string(sz.height) + " px picture: each side must be at least " +
                                            std::to_string(kMinDrawableSide) + " px and the picture at most " +
                                            std::to_string(kMaxDrawablePixels / 1'000'000) + " million px");
        }
      };
      if (!opts->size.empty()) {
        size = pictures::parse_image_size(opts->size);
        check_drawable(size);
      }
      engine::RunFolderContents log = engine::read_run_folder(opts->run_dir);
      for (const auto& note : log.notes) std::cerr << prefix << "note: " << note << "\n";
      if (opts->size.empty()) {
        size = {log.scenario.snapshots.width_px, log.scenario.snapshots.height_px};
        check_drawable(size);
      }
      if (!opts->compare.empty()) {
        const render::ImageSize grid = compare_grid_size(size, opts->compare.size() + 1);
        if (!common::frame_size_fits(grid.width, grid.height)) {
          throw pictures::PictureInputError(
              "--compare with " + std::to_string(opts->compare.size() + 1) + " runs makes a " +
              std::to_string(grid.width) + "x" + std::to_string(grid.height) + " px picture, beyond " +
              std::to_string(kMaxDrawablePixels / 1'000'000) + " million px or " +
              std::to_string(common::kMaxImageSidePx) + " px a side: give a smaller --size");
        }
      }
      bool overview = opts->overview;
      if (!opts->at.empty()) {
        for (double t : opts->at) times.push_back(log.checked_time(t));
      } else if (!opts->overview && !want_frames && !want_video && !opts->plots && opts->compare.empty()) {
        std::vector<double> skipped;
        for (double t : log.scenario.snapshots.times_s) (log.covers(t) ? times : skipped).push_back(t);
        if (!skipped.empty() && !opts->quiet) {
          std::cerr << prefix << "note: the run ends at " << log.end_s() << " s; snapshot time(s) "
                    << join_times(skipped) << " s left out\n";
        }
        if (times.empty()) {
          if (!opts->quiet) std::cerr << prefix << "note: no snapshot times within the run: drawing the overview\n";
          overview = true;
        }
      }
      opts->overview = overview;
      if (want_frames) pictures::video_times(log, opts->fps);  // checks the frame rate
      if (want_video) {
        pictures::video_frame_times(log, opts->video_fps, opts->speed);  // checks --fps and --speed
        if (pictures::find_program("ffmpeg").empty()) {                  // before anything is written
          throw pictures::PictureInputError(
              "cannot make the video: ffmpeg is not installed (Debian: apt-get install ffmpeg, or "
              "scripts/install-deps.sh); --frames FPS writes the frames as PNG files instead");
        }
      }
      out = opts->out.empty() ? std::filesystem::path(opts->run_dir) : std::filesystem::path(opts->out);
      pictures::prepare_output_folder(out);
      pictures::PictureStyle style;
      style.collision_circles = !opts->no_collision_circles;
      style.formation_links = !opts->no_links;
      style.trail_s = opts->trail_s;
      style.legend = !opts->no_legend;
      style.crop = opts->crop;
      style.scale = opts->scale;
      if (opts->plots) {
        const std::vector<std::filesystem::path> dirs(opts->run_dirs.begin(), opts->run_dirs.end());
        series = pictures::read_run_series(dirs);
      }
      const bool need_pictures =
          !times.empty() || opts->overview || want_frames || want_video || !opts->compare.empty();
      if (need_pictures) pictures = std::make_unique<pictures::RunPictures>(std::move(log), style);
      for (const auto& dir : opts->compare)
        compared.push_back(std::make_unique<pictures::RunPictures>(engine::read_run_folder(dir), style));
    } catch (const engine::RunFolderError& e) {
      return input_error(e);
    } catch (const pictures::PictureInputError& e) {
      return input_error(e);
    }

    std::unique_ptr<render::FrameRenderer> renderer;
    try {
      if (pictures) renderer = std::make_unique<render::FrameRenderer>(size, pictures::scaled_frame_style(opts->scale));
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
        for (const auto& path : pictures::write_snapshots(*pictures, *renderer, times, out)) {
          if (!opts->quiet) std::cout << "wrote " << path.string() << "\n";
        }
      }
      if (opts->overview) {
        const auto path = pictures::write_overview(*pictures, *renderer, out);
        if (!opts->quiet) std::cout << "wrote " << path.string() << "\n";
      }
      if (!compared.empty()) {
        std::vector<render::Image> panels{renderer->render(pictures->overview())};
        for (const auto& c : compared) panels.push_back(renderer->render(c->overview()));
        const auto path = out / "overview_compare.png";
        render::write_png(path.string(), panel_grid(panels));
        if (!opts->quiet) std::cout << "wrote " << path.string() << "\n";
        // The runs drawn over each other, and their comparison table (engine/run_comparison.hpp).
        // Only runs of RUN_DIR's robots (the same scenario) are drawn over it and tabulated.
        std::vector<const pictures::RunPictures*> others;
        std::vector<std::string> labels;
        std::string table;
        for (std::size_t c = 0; c < compared.size(); ++c) {
          if (compared[c]->log().robot_count != pictures->log().robot_count) {
            if (!opts->quiet)
              std::cerr << prefix << "note: " << opts->compare[c] << " has other robots: not overlaid\n";
            continue;
          }
          others.push_back(compared[c].get());
          labels.push_back(compared[c]->log().dir.filename().string() + " (" +
                           engine::controller_label(compared[c]->log()) + ")");
          try {
            table += engine::compare_runs_table(opts->run_dir, opts->compare[c]) + "\n";
          } catch (const engine::RunFolderError& e) {
            if (!opts->quiet) std::cerr << prefix << "note: no comparison table: " << e.what() << "\n";
          }
        }
        if (!others.empty()) {
          const auto overlay = out / "overlay_compare.png";
          render::write_png(overlay.string(), renderer->render(pictures::overlay_frame(*pictures, others, labels)));
          if (!opts->quiet) std::cout << "wrote " << overlay.string() << "\n";
        }
        if (!table.empty()) {
          common::write_file_atomically(out / "compare.txt", table);
          if (!opts->quiet) std::cout << table << "wrote " << (out / "compare.txt").string() << "\n";
        }
      }
      if (opts->plots) {
        for (const auto& path : pictures::write_run_plots(series, out)) {
          if (!opts->quiet) std::cout << "wrote " << path.string() << "\n";
        }
      }
      for (const auto& [file, gif] : {std::pair{opts->video, false}, std::pair{opts->gif, true}}) {
        if (file.empty()) continue;
        pictures::VideoSettings v;
        v.file = file;
        v.gif = gif;
        v.fps = opts->video_fps;
        v.speed = opts->speed;
        const std::size_t total = pictures::video_frame_times(pictures->log(), v.fps, v.speed).size();
        if (!opts->quiet) {
          std::fprintf(stderr, "%s%s: %zu frames (%g s of simulation at %g x real time, %g fps): a %.1f s clip\n",
                       prefix.c_str(), file.c_str(), total, pictures->log().end_s() - pictures->log().start_s(),
                       v.speed, v.fps, static_cast<double>(total) / v.fps);
        }
        Progress progress(prefix, "video frame", opts->quiet);
        const pictures::FrameProgress report = [&](std::size_t done, std::size_t all) {
          progress(done, all);
          progress_open = progress.open();
        };
        const std::size_t count = pictures::write_video(*pictures, *renderer, v, report);
        if (!opts->quiet) std::cout << "wrote " << file << " (" << count << " frames)\n";
      }
      if (want_frames) {
        const std::size_t total = pictures::video_times(pictures->log(), opts->fps).size();
        if (!opts->quiet) {
          std::fprintf(stderr, "%swriting %zu PNG frames (%g s at %g fps) into %s%s\n", prefix.c_str(), total,
                       pictures->log().end_s() - pictures->log().start_s(), opts->fps,
                       (out / "frames").string().c_str(),
                       total > 1000 ? "; --video FILE --speed X makes a shorter clip directly" : "");
        }
        Progress progress(prefix, "frame", opts->quiet);
        const pictures::FrameProgress report = [&](std::size_t done, std::size_t all) {
          progress(done, all);
          progress_open = progress.open();
        };
        const std::size_t count = pictures::write_frames(*pictures, *renderer, opts->fps, out, report);
        if (!opts->quiet) {
          const std::filesystem::path frames_dir = out / "frames";
          std::cout << "wrote " << count << " frames: " << (frames_dir / pictures::frame_file_name(0)).string()
                    << " .. " << (frames_dir / pictures::frame_file_name(count - 1)).string() << "\n";
          std::ostringstream rate;
          rate << opts->fps;
          const bool odd = size.width % 2 != 0 || size.height % 2 != 0;
          std::cout << "make the video with:\n  ffmpeg -framerate " << rate.str() << " -i "
                    << shell_word((frames_dir / "%06d.png").string()) << " -c:v libx264 -pix_fmt yuv420p "
                    << (odd ? "-vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' " : "") << shell_word((out / "video.mp4").string())
                    << "\n";
        }
      }
    } catch (const engine::RunFolderError& e) {
      if (progress_open) std::cerr << "\n";
      return input_error(e);
    } catch (const pictures::PictureInputError& e) {
      if (progress_open) std::cerr << "\n";
      return input_error(e);
    } catch (const common::OutputError& e) {
      std::cout.flush();
      if (progress_open) std::cerr << "\n";
      std::cerr << prefix << e.what() << " (every picture written before is whole)\n";
      return exit_code_for(e);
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
