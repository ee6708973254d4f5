#pragma once
// The one run pipeline (what `hybridnav run`, Python's run(), campaigns and an installed C++ user
// call): scenario -> controller -> physical-setup check -> run -> run folder (staged: --out is
// absent, the previous run or the whole new run) -> snapshots and plots. The pictures are drawn by
// pictures/, a layer above engine/, so they come in as a step the caller passes
// (pictures::run_folder_pictures in pictures/run_pictures.hpp draws the scenario's snapshots and plots).

#include "engine/controller_setup.hpp"
#include "engine/run.hpp"
#include "engine/run_settings.hpp"
#include "engine/run_summary.hpp"
#include "worlds/scenario.hpp"

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace hybridnav::engine {

/// What the picture step drew into a run folder (paths inside it) and what it could not draw.
struct RunFolderPictures {
  std::vector<std::filesystem::path> snapshots;
  std::vector<std::filesystem::path> plots;
  std::vector<std::string> errors;  ///< a picture that could not be drawn ("cannot draw the plots: ...")
};

/// Draws a finished run's pictures into its folder (folder, the run's scenario). Throws
/// common::OutputError when a picture cannot be written (the run then fails as a whole); any other
/// problem goes into errors and keeps the other outputs.
using RunPictureStep = std::function<RunFolderPictures(const std::filesystem::path& folder, const worlds::Scenario&)>;

/// How to run a scenario through the pipeline.
struct RunRequest {
  RunMode mode{RunMode::Physics};
  std::filesystem::path out;  ///< the run folder (empty: none, nothing written, no pictures)
  bool force{false};          ///< replace a previous run in out
  /// true: written in a staging folder beside out under a lock, moved into place when whole
  /// (StagedRunFolder). false: written into out directly (a campaign's runs/NNNNNN.tmp, which
  /// the campaign stages itself).
  bool staged{true};
  /// Check the physical setup (robots::validate_config) before any folder is made; a campaign
  /// turns it off: there a bad setup is a failed run, recorded in its folder.
  bool check_setup{true};
  RunPictureStep pictures;  ///< nullptr: no snapshots or plots
  /// Everything else (progress, time limit, cancel, tables, observers); its out_dir and force are
  /// set by the pipeline.
  RunSettings settings;
  /// When the commit finds a folder that appeared at out meanwhile: the complete run is left in
  /// staging, and its path is written here (before the common::OutputError is rethrown).
  std::filesystem::path* kept_staging{nullptr};
};

/// What the pipeline produced.
struct PipelineResult {
  RunResult run;
  std::vector<std::filesystem::path> snapshots;  ///< in the final folder
  std::vector<std::filesystem::path> plots;      ///< in the final folder
  std::vector<std::string> picture_errors;       ///< pictures that could not be drawn
  std::vector<std::string> replaced;             ///< a previous run's files that force replaced
  /// Whether the run completed and every picture was drawn (`hybridnav run`'s exit status 0).
  bool ok() const { return run.ok && picture_errors.empty(); }
};

/// Checks that a scenario can be run in mode, changing nothing: in physics mode the Bullet world
/// (no overlaps, robots inside the arena, ...). Throws std::invalid_argument saying what is wrong.
void check_physical_setup(const worlds::Scenario& scenario, RunMode mode);

/// Runs scenario with its built controller into request.out. Throws std::invalid_argument (the
/// physical setup), RunFolderRefused or common::FolderBusy (out cannot take the run; nothing
/// changed), common::OutputError (a file cannot be written; out is left as it was). A failure
/// inside the run is not thrown: it ends in result.run (status "failed"), the folder written.
PipelineResult run_pipeline(const worlds::Scenario& scenario, const ControllerSetup& setup, const RunRequest& request);

/// The same, building the controller first (throws worlds::ScenarioError as build_controller does).
PipelineResult run_pipeline(const worlds::Scenario& scenario, const RunRequest& request);

}  // namespace hybridnav::engine
