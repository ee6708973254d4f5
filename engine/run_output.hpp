#pragma once
// The files of a run directory: summary.json, trajectory.csv, events.csv, scenario.yaml. Numbers
// are written in their shortest round-trip form, so equal runs give equal bytes.

#include <array>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace hybridnav::engine {

/// Creates dir for a run. A non-empty dir is refused unless force; with force the previous run's
/// outputs are removed (remove_run_outputs) and anything else is left alone. Throws
/// std::runtime_error with the reason.
void prepare_run_directory(const std::filesystem::path& dir, bool force);

/// Checks that dir can take a run's outputs (absent, an empty folder, or with force any folder),
/// without changing anything. Throws std::runtime_error with the reason.
void check_run_directory(const std::filesystem::path& dir, bool force);

/// Removes from dir only the files hybridnav writes into a run folder: summary.json,
/// trajectory.csv, timeseries.csv, events.csv, scenario.yaml, overview.png, snapshots/t_*.png,
/// frames/NNNNNN.png and the run plots plots/{V,distances,clearance,gains,chi,wheels,saturation,
/// slip,safety}.png (then snapshots/, frames/ and plots/ when they are left empty). Returns the removed
/// paths, relative to dir. Anything else (a user's notes, other pictures) stays.
std::vector<std::string> remove_run_outputs(const std::filesystem::path& dir);

/// The file names of a run's plots in DIR/plots/ (hybridnav render --plots, snapshots.plots): the
/// only names the plot writer may use, so that remove_run_outputs knows them.
inline constexpr std::array<std::string_view, 9> kRunPlotFiles{
    "V.png", "distances.png", "clearance.png", "gains.png", "chi.png", "wheels.png", "saturation.png", "slip.png", "safety.png"};
/// Whether name is one of kRunPlotFiles.
bool is_run_plot_file(std::string_view name);

/// A fresh staging folder beside dir ("DIR.tmp.PID") for a run that appears in dir only when it
/// is complete; stale staging folders of dead processes are removed first.
std::filesystem::path make_staging_directory(const std::filesystem::path& dir);

/// Moves a complete run from staging into dir: a rename when dir is absent or empty (or holds
/// only a previous run's outputs, which are removed first); otherwise, with the user's files in
/// dir, the previous outputs are removed and the new files moved in one by one, summary.json
/// last. removed receives what was removed. Throws std::runtime_error.
void commit_run_directory(const std::filesystem::path& staging, const std::filesystem::path& dir,
                          std::vector<std::string>& removed);

/// The shortest text that reads back to v ("0.1", "1e-05", "3"); non-finite values are refused.
std::string format_number(double v);

/// Writes content to path through a temporary file and a rename.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// One line of events.csv.
struct RunEvent {
  double t_s{0.0};
  std::string kind;    ///< jump, xi_empty, collision, stall, converged, contact_robot_robot, ...
  std::string detail;
};

/// Numeric rows kept in memory (a trajectory for Python): values row by row, columns.size() per row.
struct NumericTable {
  std::vector<std::string> columns;
  std::vector<double> values;
  std::size_t rows() const { return columns.empty() ? 0 : values.size() / columns.size(); }
};

/// A CSV file written row by row, with a fixed header; optionally the numbers also (or only) go
/// to a NumericTable.
/// One CSV field: text as is, or quoted (quotes doubled) when it holds a comma or a quote; line
/// breaks inside become " | " (a trailing one is dropped, carriage returns too), so a row stays one line.
std::string csv_field(std::string_view text);

class CsvWriter {
 public:
  /// Writes path (none when path is empty) and, when capture is given, appends every number to it
  /// (its columns are set here). Throws std::runtime_error when path cannot be written.
  CsvWriter(const std::filesystem::path& path, const std::vector<std::string>& columns,
            NumericTable* capture = nullptr);
  /// Appends the header and every row to text (for files written whole, e.g. atomically).
  CsvWriter(std::string& text, const std::vector<std::string>& columns);
  /// Starts a row; fields are appended with add() and the row ends with end_row().
  CsvWriter& add(double v);
  CsvWriter& add(std::size_t v);
  CsvWriter& add(std::string_view text);  ///< as csv_field(text) (not captured: NaN)
  void end_row();
  void close();
  std::size_t rows() const { return rows_; }

 private:
  void separator();
  void write_header(const std::vector<std::string>& columns);
  bool writes_text() const { return file_ || text_ != nullptr; }  // a file or a string receives the rows
  std::ofstream out_;
  std::string* text_{nullptr};
  std::filesystem::path path_;
  std::size_t columns_;
  std::size_t field_{0};
  std::size_t rows_{0};
  std::string line_;
  NumericTable* capture_{nullptr};
  bool file_{true};
};

/// Writes events.csv (t_s, kind, detail).
void write_events(const std::filesystem::path& path, const std::vector<RunEvent>& events);

}  // namespace hybridnav::engine
