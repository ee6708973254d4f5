#pragma once
// The files of a run directory: summary.json, trajectory.csv, events.csv, scenario.yaml. Numbers
// are written in their shortest round-trip form, so equal runs give equal bytes.

#include "common/csv_text.hpp"
#include "common/file_output.hpp"
#include "common/number_text.hpp"

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace hybridnav::engine {

/// Writes content to path whole or not at all (common/file_output.hpp).
using common::write_file_atomically;

/// One line of events.csv.
struct RunEvent {
  double t_s{0.0};
  std::string kind;  ///< jump, xi_empty, collision, stall, converged, contact_robot_robot, ...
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

class CsvWriter {
 public:
  /// Writes path (none when path is empty) and, when capture is given, appends every number to it
  /// (its columns are set here). Throws common::OutputError when path cannot be written.
  CsvWriter(const std::filesystem::path& path, const std::vector<std::string>& columns,
            NumericTable* capture = nullptr);
  /// Appends the header and every row to text (for files written whole, e.g. atomically).
  CsvWriter(std::string& text, const std::vector<std::string>& columns);
  /// Starts a row; fields are appended with add() and the row ends with end_row().
  CsvWriter& add(double v);
  CsvWriter& add(std::size_t v);
  CsvWriter& add(std::string_view text);  ///< as common::csv_field(text) (not captured: NaN)
  void end_row();
  /// Writes out, fsyncs and closes the file; throws common::OutputError (a full disk shows here).
  void close();
  std::size_t rows() const { return rows_; }

 private:
  void separator();
  void write_header(const std::vector<std::string>& columns);
  bool writes_text() const { return file_ || text_ != nullptr; }  // a file or a string receives the rows
  common::OutputFile out_;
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
