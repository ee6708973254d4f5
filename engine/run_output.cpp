#include "engine/run_output.hpp"

#include "common/number_text.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace hybridnav::engine {

namespace fs = std::filesystem;

CsvWriter::CsvWriter(const fs::path& path, const std::vector<std::string>& columns, NumericTable* capture)
    : path_(path), columns_(columns.size()), capture_(capture), file_(!path.empty()) {
  if (capture_) {
    capture_->columns = columns;
    capture_->values.clear();
  }
  if (!file_) return;
  out_ = common::OutputFile(path);
  write_header(columns);
}

CsvWriter::CsvWriter(std::string& text, const std::vector<std::string>& columns)
    : text_(&text), columns_(columns.size()), file_(false) {
  write_header(columns);
}

void CsvWriter::write_header(const std::vector<std::string>& columns) {
  std::string header;
  for (std::size_t i = 0; i < columns.size(); ++i) header += (i ? "," : "") + common::csv_field(columns[i]);
  header.push_back('\n');
  if (file_) out_.write(header);
  if (text_) *text_ += header;
}

void CsvWriter::separator() {
  if (field_++ > 0) line_.push_back(',');
}

CsvWriter& CsvWriter::add(double v) {
  separator();
  if (capture_) capture_->values.push_back(v);
  if (writes_text()) line_ += common::run_file_number(v);
  return *this;
}

CsvWriter& CsvWriter::add(std::size_t v) {
  separator();
  if (capture_) capture_->values.push_back(static_cast<double>(v));
  if (writes_text()) line_ += std::to_string(v);
  return *this;
}

CsvWriter& CsvWriter::add(std::string_view text) {
  separator();
  if (capture_) capture_->values.push_back(std::numeric_limits<double>::quiet_NaN());
  if (writes_text()) line_ += common::csv_field(text);
  return *this;
}

void CsvWriter::end_row() {
  if (field_ != columns_) {
    throw std::logic_error("CSV row of " + path_.string() + " has " + std::to_string(field_) + " fields, header has " +
                           std::to_string(columns_));
  }
  line_.push_back('\n');
  if (file_) out_.write(line_);
  if (text_) *text_ += line_;
  line_.clear();
  field_ = 0;
  ++rows_;
}

void CsvWriter::close() {
  if (!file_) return;
  out_.close();
}

void write_events(const fs::path& path, const std::vector<RunEvent>& events) {
  CsvWriter csv(path, {"t_s", "kind", "detail"});
  for (const auto& e : events) {
    csv.add(e.t_s).add(e.kind).add(e.detail);
    csv.end_row();
  }
  csv.close();
}

}  // namespace hybridnav::engine
