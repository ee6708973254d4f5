#pragma once
// Videos of a run: frames rendered at the video's frame rate, `speed` times faster than real time,
// piped as raw RGBA to ffmpeg (H.264 MP4, or an animated GIF with its own palette). Nothing is
// written to disk but the video itself.

#include "pictures/run_pictures.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace hybridnav::pictures {

/// How a video is made.
struct VideoSettings {
  std::filesystem::path file;    ///< out.mp4 (H.264) or out.gif
  bool gif{false};               ///< an animated GIF instead of MP4
  double fps{30.0};              ///< video frames per second (0 < fps <= 120)
  double speed{1.0};             ///< simulated seconds per video second (0 < speed <= 10000)
  std::string ffmpeg{"ffmpeg"};  ///< the program (searched on PATH when it has no '/')
};

/// The simulated times of the frames: start, start + speed / fps, ... up to the end (the last
/// frame at or before it). Throws PictureInputError for a bad fps or speed.
std::vector<double> video_frame_times(const engine::RunFolderContents& log, double fps, double speed);

/// The full path of ffmpeg (PATH search), or "" when it is not installed.
std::string find_program(const std::string& name);

/// Renders the frames and encodes them with ffmpeg; returns the number of frames. Throws
/// PictureInputError when ffmpeg is missing (saying how to install it) and std::runtime_error when
/// it fails (its own messages are on stderr).
std::size_t write_video(const RunPictures& pictures, render::FrameRenderer& renderer, const VideoSettings& settings,
                        const FrameProgress& progress = {});

}  // namespace hybridnav::pictures
