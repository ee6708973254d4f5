#pragma once
// The picture step of the run pipeline (engine/run_pipeline.hpp): a finished run folder's
// snapshots at the scenario's snapshot times and, with snapshots.plots, its plots in plots/.

#include "engine/run_pipeline.hpp"
#include "worlds/scenario.hpp"

#include <filesystem>

namespace hybridnav::pictures {

/// Draws folder's snapshots (snapshots/t_*.png, when the scenario has snapshot times) and plots
/// (plots/, with snapshots.plots). A picture that cannot be drawn is an entry of errors; one that
/// cannot be written throws common::OutputError. Pass it as engine::RunRequest::pictures.
engine::RunFolderPictures draw_run_folder_pictures(const std::filesystem::path& folder,
                                                   const worlds::Scenario& scenario);

}  // namespace hybridnav::pictures
