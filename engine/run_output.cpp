#include "engine/run_output.hpp"

#include <unistd.h>

#include <functional>
#include <thread>
#include <charconv>
#include <limits>
#include <cmath>
#include <stdexcept>
#include <system_error>

namespace hybridnav::engine {

namespace fs = std::filesystem;

void prepare_run_directory(const fs::path& dir, bool force) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw std::runtime_error("--out " + dir.string() + " exists and is not a folder");
    const bool empty = fs::is_empty(dir, ec);
    if (!empty && !force) {
      throw std::runtime_error("--out " + dir.string() + " is not empty; choose another folder or pass --force");
    }
    if (!empty) {
      for (const char* name : {"summary.json", "trajectory.csv", "timeseries.csv", "events.csv", "scenario.yaml", "snapshots",
                               "frames", "plots"}) {
        fs::remove_all(dir / name, ec);
        if (ec) throw std::runtime_error("cannot remove " + (dir / name).string() + ": " + ec.message());
      }
    }
    return;
  }
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir.string() + ": " + ec.message());
}

std::string format_number(double v) {
  if (!std::isfinite(v)) throw std::runtime_error("refusing to write a non-finite number to a run file");
  if (v == 0.0) return "0";  // also -0
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

void write_file_atomically(const fs::path& path, std::string_view content) {
  // A temporary name unique to this process and thread, so that concurrent writers (shards of a
  // campaign sharing a folder, worker threads) never write into each other's temporary file.
  const std::size_t thread = std::hash<std::thread::id>{}(std::this_thread::get_id());
  const fs::path tmp = path.string() + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(thread);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.string() + " (disk full?)");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error("cannot rename " + tmp.string() + " to " + path.string() + ": " + ec.message());
  }
}

CsvWriter::CsvWriter(const fs::path& path, const std::vector<std::string>& columns, NumericTable* capture)
    : path_(path), columns_(columns.size()), capture_(capture), file_(!path.empty()) {
  if (capture_) {
    capture_->columns = columns;
    capture_->values.clear();
  }
  if (!file_) return;
  out_.open(path, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write " + path.string());
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i) out_ << ',';
    out_ << columns[i];
  }
  out_ << '\n';
}

void CsvWriter::separator() {
  if (field_++ > 0) line_.push_back(',');
}

CsvWriter& CsvWriter::add(double v) {
  separator();
  if (capture_) capture_->values.push_back(v);
  if (file_) line_ += format_number(v);
  return *this;
}

CsvWriter& CsvWriter::add(std::size_t v) {
  separator();
  if (capture_) capture_->values.push_back(static_cast<double>(v));
  if (file_) line_ += std::to_string(v);
  return *this;
}

CsvWriter& CsvWriter::add(std::string_view text) {
  separator();
  if (capture_) capture_->values.push_back(std::numeric_limits<double>::quiet_NaN());
  if (!file_) return *this;
  if (text.find_first_of(",\"\n") == std::string_view::npos) {
    line_ += text;
  } else {
    line_.push_back('"');
    for (char c : text) {
      if (c == '"') line_.push_back('"');
      line_.push_back(c == '\n' ? ' ' : c);
    }
    line_.push_back('"');
  }
  return *this;
}

void CsvWriter::end_row() {
  if (field_ != columns_) {
    throw std::logic_error("CSV row of " + path_.string() + " has " + std::to_string(field_) + " fields, header has " +
                           std::to_string(columns_));
  }
  line_.push_back('\n');
  if (file_) out_ << line_;
  line_.clear();
  field_ = 0;
  ++rows_;
}

void CsvWriter::close() {
  if (!file_) return;
  out_.flush();
  if (!out_) throw std::runtime_error("cannot write " + path_.string() + " (disk full?)");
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
