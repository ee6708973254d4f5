#pragma once
// A run folder's life: refused or accepted as --out, written in a staging folder beside it under
// a lock, and moved into place only when complete, so that --out is always absent, a previous
// complete run, or the new complete run. Only what hybridnav made is ever removed: each folder it
// makes holds the marker file .hybridnav-run (docs/outputs.md).

#include "common/folder_lock.hpp"

#include <array>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hybridnav::engine {

/// The marker file of a folder hybridnav made for a run (a run's --out, a campaign's runs/NNNNNN).
inline constexpr std::string_view kRunMarkerFile = ".hybridnav-run";

/// An --out that cannot take a run (not a folder, not empty without --force, not hybridnav's):
/// nothing was changed. The CLI's exit status 2.
class RunFolderRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The file names of a run's plots in DIR/plots/ (hybridnav render --plots, snapshots.plots): the
/// only names the plot writer may use, so that remove_run_outputs knows them.
inline constexpr std::array<std::string_view, 10> kRunPlotFiles{
    "V.png",   "target_distance.png", "distances.png",  "clearance.png", "gains.png",
    "chi.png", "wheels.png",          "saturation.png", "slip.png",      "safety.png"};
/// Whether name is one of kRunPlotFiles.
bool is_run_plot_file(std::string_view name);

/// Whether dir holds the marker of a folder hybridnav made.
bool is_hybridnav_run_folder(const std::filesystem::path& dir);

/// Whether dir is a staging folder hybridnav made: it has the marker, or its process was killed
/// before the marker was in place (empty, or holding only the marker's temporary file).
bool is_hybridnav_staging(const std::filesystem::path& dir);

/// Writes dir's marker (fsynced). Throws common::OutputError.
void write_run_marker(const std::filesystem::path& dir);

/// Checks, changing nothing, that dir can take a run: absent, an empty folder, or (with force) a
/// folder hybridnav made or one that holds none of a run's file names. Throws RunFolderRefused.
void check_run_directory(const std::filesystem::path& dir, bool force);

/// check_run_directory, then creates dir and its marker, and with force removes the previous
/// run's outputs (remove_run_outputs). For writing a run in place (campaign runs, tests).
void prepare_run_directory(const std::filesystem::path& dir, bool force);

/// Removes from a folder hybridnav made only the files it writes into a run folder: summary.json,
/// trajectory.csv, timeseries.csv, events.csv, scenario.yaml, run.json, overview.png,
/// snapshots/t_*.png, frames/NNNNNN.png and plots/{kRunPlotFiles} (then snapshots/, frames/ and
/// plots/ when left empty), the marker last. Returns the removed paths relative to dir. A folder
/// without the marker is left as it is (nothing returned). Anything else (a user's notes) stays.
std::vector<std::string> remove_run_outputs(const std::filesystem::path& dir);

/// The entries of dir that remove_run_outputs would leave (a user's files), relative to dir.
std::vector<std::string> foreign_entries(const std::filesystem::path& dir);

/// Moves the complete run in staging into dir (which the caller has locked): a rename that never
/// replaces a folder when dir is absent or empty (or holds only hybridnav's outputs, removed
/// first); otherwise, with a user's files in dir, the outputs are moved in one by one, last_file
/// last. Everything is fsynced first. removed receives what was replaced. Throws
/// common::OutputError (staging is then left whole).
void commit_run_directory(const std::filesystem::path& staging, const std::filesystem::path& dir,
                          std::vector<std::string>& removed, std::string_view last_file = "summary.json");

/// A run being written: locks --out, checks it, and makes the staging folder beside it
/// ("OUT.tmp.PID", with the marker); commit() moves the finished run into place. A StagedRunFolder
/// destroyed without commit() removes its staging folder, so a failed or interrupted run leaves
/// --out as it was. A symlinked --out is followed: the run lands in the folder it points to.
class StagedRunFolder {
 public:
  /// Throws common::FolderBusy (another writer), RunFolderRefused or common::OutputError.
  StagedRunFolder(const std::filesystem::path& out, bool force);
  StagedRunFolder(const StagedRunFolder&) = delete;
  StagedRunFolder& operator=(const StagedRunFolder&) = delete;
  ~StagedRunFolder();

  /// Where the run's files are written until commit().
  const std::filesystem::path& staging() const { return staging_; }
  /// The folder the run lands in (--out, or the target of a symlinked --out).
  const std::filesystem::path& destination() const { return out_; }
  /// Moves the run into place; returns the previous run's files it replaced. Throws
  /// common::OutputError, leaving the staging folder (and so the complete run) where it is.
  std::vector<std::string> commit();
  /// Leaves the staging folder in place after a failed commit (its path is in the error).
  void keep_staging() { keep_ = true; }

 private:
  std::filesystem::path out_;
  common::FolderLock lock_;
  std::filesystem::path staging_;
  bool committed_{false};
  bool keep_{false};
};

/// A fresh staging folder beside dir ("DIR.tmp.PID") with the marker; stale staging folders of
/// dead processes are removed first. Throws common::OutputError.
std::filesystem::path make_staging_directory(const std::filesystem::path& dir);

}  // namespace hybridnav::engine
