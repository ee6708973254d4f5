#pragma once
// Pictures of a run (the glue between engine/ outputs and render/): Robotarium-style snapshots at
// any time, an overview figure of the whole run (like the paper's Figures 3-5), and video frames.
// Curves are zero sets of the scenario's polynomials (pictures/zero_set.hpp), computed once per
// run; robots come from trajectory.csv, interpolated linearly between samples.

#include "engine/run_folder_contents.hpp"
#include "render/color.hpp"
#include "render/frame.hpp"
#include "render/frame_renderer.hpp"
#include "render/image.hpp"

#include <cstddef>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hybridnav::pictures {

/// A picture request that cannot be met: a time outside the run, a bad size, a style out of range,
/// an output folder that cannot be written (the user's input: exit code 2). Reading the run folder
/// itself throws engine::RunFolderError.
class PictureInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// How run pictures look, on top of render::FrameStyle.
struct PictureStyle {
  render::Color patrol_curve{render::Color::rgb8(85, 85, 85)};  ///< patrol curves (solid)
  double patrol_width_px{2.0};
  render::Color workspace_bound{render::Color::rgb8(150, 150, 150)};  ///< obstacles without a body
  double workspace_width_px{1.5};
  render::Color obstacle_zero_set{render::Color::rgb8(185, 45, 45)};  ///< zero sets around bodies
  double obstacle_zero_set_width_px{1.5};
  double dash_px{8.0};
  double gap_px{5.0};
  double goal_size_px{18.0};
  double trail_width_px{2.0};
  bool collision_circles{true};  ///< faint circle of the collision radius around each P
  bool formation_links{true};    ///< dashed links between robots tied by a formation polynomial
  double trail_s{-1.0};          ///< trail length (s); negative: the scenario's snapshots.trail_s (0: whole path)
  double trail_spacing_m{5e-4};  ///< trail vertices closer than this to the previous one are skipped
  bool legend{true};             ///< a band below the arena: caption, 0.5 m scale bar, arena bounds, legend
  bool crop{false};              ///< show only the robots' extent over the run (plus a margin), not the arena
  double scale{1.0};             ///< multiplies line widths and marker sizes (large figures; see scaled_frame_style)
};

/// FrameStyle with every font size, border and margin multiplied by scale (0.25..8).
render::FrameStyle scaled_frame_style(double scale);

/// A curve, a goal point or a link derived from the scenario's polynomials.
struct PatrolCurve {
  std::vector<std::size_t> robots;               ///< 0-based robots that patrol it
  std::vector<std::vector<render::Vec2>> lines;  ///< polylines (world frame, m)
  std::vector<bool> closed;                      ///< one per line
  std::vector<render::Vec2> goals;               ///< isolated common zeros (goal points)
};

/// Every picture of one run; the zero sets are extracted once, in the constructor.
class RunPictures {
 public:
  explicit RunPictures(engine::RunFolderContents log, PictureStyle style = {});

  /// The arena at time t_s (checked against the run, see engine::RunFolderContents::checked_time): obstacles, curves,
  /// goals, trails, links, robots; caption "experiment2 - hybrid - t = 10.0 s" (the scenario, the
  /// controller, the time); with style.legend the legend, scale bar and bounds below the arena.
  render::Frame snapshot(double t_s) const;
  /// The whole run: whole paths, start poses as ghosts, end poses, curves, obstacles, goals; caption
  /// "experiment2 - hybrid - t = 0.0 .. 60.0 s".
  render::Frame overview() const;

  const engine::RunFolderContents& log() const { return log_; }
  const PictureStyle& style() const { return style_; }
  /// The patrol curves and goal points (one entry per patrol item of the scenario).
  const std::vector<PatrolCurve>& patrol() const { return patrol_; }
  /// Pairs of 0-based robots tied by a formation polynomial (a < b).
  const std::vector<std::pair<std::size_t, std::size_t>>& formation_pairs() const { return pairs_; }
  /// The trail length used (s); 0: the whole path.
  double trail_s() const;

 private:
  render::Frame static_frame() const;
  void add_legend(render::Frame& frame, bool overview) const;
  render::RobotDrawing robot_drawing(std::size_t robot, const engine::RobotSample& pose) const;
  render::Trail trail(std::size_t robot, double from_s, double to_s) const;

  engine::RunFolderContents log_;
  PictureStyle style_;
  std::vector<render::Curve> curves_;  // obstacles' and patrol zero sets
  std::vector<render::ObstacleBody> bodies_;
  std::vector<render::GoalMarker> goals_;
  std::vector<PatrolCurve> patrol_;
  std::vector<std::pair<std::size_t, std::size_t>> pairs_;
};

/// The snapshot file name of time t_s (s) in a run that ends at last_s (s): "t_010.00.png". The
/// integer part is padded to last_s's digits (at least 3) so that names sort by time; `decimals`
/// is the same for every snapshot of a folder (snapshot_decimals).
std::string snapshot_file_name(double t_s, double last_s, int decimals = 2);
/// Decimals for the file names of snapshots at these times (s): 2, or 3 when a time needs them.
int snapshot_decimals(const std::vector<double>& times_s);
/// "000123.png": the video frame file name for frame index i (6 digits).
std::string frame_file_name(std::size_t index);
/// "experiment2 \u00b7 hybrid \u00b7 ": the scenario and the controller, as captions begin.
std::string controller_prefix(const engine::RunFolderContents& log);
/// The caption for time t_s: "t = 10.0 s", "t = 0.05 s" (as many decimals as t has, 1 to 3, like the file name).
std::string time_caption(double t_s);

/// Video frame times: start, start + 1/fps, ... up to the end of the run. Throws
/// PictureInputError unless fps is finite and in (0, 1000].
std::vector<double> video_times(const engine::RunFolderContents& log, double fps);

/// Parses "WxH" (e.g. "1280x800"); throws PictureInputError for anything else or a side outside
/// 1..16384 px.
render::ImageSize parse_image_size(std::string_view text);

/// Creates dir (and its parents) and checks that a file can be written there; throws
/// common::OutputError when the storage fails (ENOSPC, EIO, ...) and PictureInputError("cannot write
/// into <dir>: <reason>") when the path cannot be used (not a folder, no permission).
void prepare_output_folder(const std::filesystem::path& dir);

/// Renders a snapshot per time into out_dir/snapshots/ and returns the files written.
std::vector<std::filesystem::path> write_snapshots(const RunPictures& pictures, render::FrameRenderer& renderer,
                                                   const std::vector<double>& times_s,
                                                   const std::filesystem::path& out_dir);
/// Renders the overview into out_dir/overview.png and returns its path.
std::filesystem::path write_overview(const RunPictures& pictures, render::FrameRenderer& renderer,
                                     const std::filesystem::path& out_dir);
/// Called after each video frame with (frames done, frames in total).
using FrameProgress = std::function<void(std::size_t, std::size_t)>;
/// Renders frames at video_times(fps) into out_dir/frames/000000.png, ... (earlier NNNNNN.png files
/// there are removed first) and returns how many were written.
std::size_t write_frames(const RunPictures& pictures, render::FrameRenderer& renderer, double fps,
                         const std::filesystem::path& out_dir, const FrameProgress& progress = {});

/// What `hybridnav run` does after a run: the snapshots at the scenario's snapshot times that lie
/// within the run, at its snapshot size, into run_dir/snapshots/. Returns the files written (none
/// when the scenario lists no snapshot times); throws on failure.
std::vector<std::filesystem::path> write_run_snapshots(const std::filesystem::path& run_dir);

}  // namespace hybridnav::pictures
