#pragma once
// Plots of one or more runs (the glue between a run folder's timeseries.csv, trajectory.csv and
// events.csv and render/plot.hpp): V(t) on a log axis with the jumps of k, the least pair distance
// and obstacle clearance with their thresholds, gamma1 and gamma2 (log axes) and chi, wheel speeds
// and their limit, saturation, slip, and the baselines' active constraints. Several runs (e.g.
// three controllers on one scenario) share each plot, one series per run.

#include "engine/run_folder_contents.hpp"
#include "render/image.hpp"
#include "render/plot.hpp"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace hybridnav::pictures {

/// A CSV file read as numbers: one column per header name; non-numeric and empty fields are NaN.
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> values;  ///< values[column][row]
  /// Per column, the first field that is neither empty nor a finite number, as "LINE: 'TEXT'"
  /// ("" when there is none): text columns (min_pair) have them, number columns must not.
  std::vector<std::string> not_numbers;

  /// The column's values as numbers; throws PictureInputError naming the file when it has no such
  /// column, or the file and line of a field in it that is not a finite number (only empty fields,
  /// not captured, are NaN).
  const std::vector<double>& column(const std::string& name) const;
  bool has(const std::string& name) const;
  std::size_t rows() const { return values.empty() ? 0 : values.front().size(); }
  std::filesystem::path path;
};

/// Reads a CSV file with a header line (throws PictureInputError: missing file, ragged rows).
CsvTable read_csv_table(const std::filesystem::path& path);

/// One run's data for plots.
struct RunSeries {
  std::string label;  ///< series name: the controller, or the folder when controllers repeat
  engine::RunFolderContents log;
  CsvTable series;                   ///< timeseries.csv
  CsvTable trajectory;               ///< trajectory.csv (wheel speeds)
  std::vector<double> jump_times_s;  ///< from events.csv
};

/// Reads run folders for plots; labels are the controllers (the folder names when two runs share a
/// controller). Throws PictureInputError (a run without timeseries.csv names the fix: run it again).
std::vector<RunSeries> read_run_series(const std::vector<std::filesystem::path>& dirs);

/// The plots of the runs, by file name (V.png, distances.png, gains.png, chi.png, wheels.png,
/// saturation.png, slip.png, safety.png; those without data are left out).
std::vector<std::pair<std::string, render::LinePlot>> run_plots(const std::vector<RunSeries>& runs);

/// Renders run_plots into out_dir/plots/ (size px) and returns the files written.
std::vector<std::filesystem::path> write_run_plots(const std::vector<RunSeries>& runs,
                                                   const std::filesystem::path& out_dir,
                                                   render::ImageSize size = {960, 600});

}  // namespace hybridnav::pictures
