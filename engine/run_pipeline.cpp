#include "engine/run_pipeline.hpp"

#include "common/file_output.hpp"
#include "engine/physics_run.hpp"
#include "engine/run_folder.hpp"
#include "robots/physics_world.hpp"

#include <cerrno>
#include <optional>
#include <system_error>

namespace hybridnav::engine {

void check_physical_setup(const worlds::Scenario& scenario, RunMode mode) {
  if (mode == RunMode::Physics) robots::validate_config(physics_config(scenario));
}

PipelineResult run_pipeline(const worlds::Scenario& s, const ControllerSetup& setup, const RunRequest& request) {
  namespace fs = std::filesystem;
  if (request.check_setup) check_physical_setup(s, request.mode);
  PipelineResult result;
  RunSettings settings = request.settings;
  std::optional<StagedRunFolder> folder;
  if (!request.out.empty() && request.staged) {
    folder.emplace(request.out, request.force);
    settings.out_dir = folder->staging();
    settings.force = true;
  } else {
    settings.out_dir = request.out;
    settings.force = request.force;
  }
  try {
    result.run = run_scenario(s, setup, request.mode, settings);
    std::error_code ec;
    const bool traced = !settings.out_dir.empty() && fs::file_size(settings.out_dir / "trajectory.csv", ec) > 0 && !ec;
    if (request.pictures && traced) {
      RunFolderPictures drawn = request.pictures(settings.out_dir, s);
      result.snapshots = std::move(drawn.snapshots);
      result.plots = std::move(drawn.plots);
      result.picture_errors = std::move(drawn.errors);
    }
    if (folder) result.replaced = folder->commit();
  } catch (const common::OutputError& e) {
    // A folder that appeared at out meanwhile is not replaced: the complete run stays in staging.
    if (folder && (e.error_number() == EEXIST || e.error_number() == ENOTEMPTY)) {
      folder->keep_staging();
      if (request.kept_staging != nullptr) *request.kept_staging = folder->staging();
    }
    throw;
  }
  if (folder) {
    const fs::path& dest = request.out;  // as the caller named it (a symlinked out is followed)
    for (auto& p : result.snapshots) p = dest / "snapshots" / p.filename();
    for (auto& p : result.plots) p = dest / "plots" / p.filename();
  }
  return result;
}

PipelineResult run_pipeline(const worlds::Scenario& s, const RunRequest& request) {
  const ControllerSetup setup = build_controller(s);
  return run_pipeline(s, setup, request);
}

}  // namespace hybridnav::engine
