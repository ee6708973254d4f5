#include "engine/run_output.hpp"

#include "controller/number_text.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>

#include <functional>
#include <thread>
#include <charconv>
#include <limits>
#include <cmath>
#include <stdexcept>
#include <system_error>

namespace hybridnav::engine {

namespace fs = std::filesystem;

void check_run_directory(const fs::path& dir, bool force) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir, ec)) throw std::runtime_error("--out " + dir.string() + " exists and is not a folder");
  if (!fs::is_empty(dir, ec) && !force) {
    throw std::runtime_error("--out " + dir.string() + " is not empty; choose another folder or pass --force");
  }
}

namespace {

bool is_snapshot_name(const std::string& n) {  // t_012.50.png
  return n.size() > 6 && n.starts_with("t_") && n.ends_with(".png") &&
         std::all_of(n.begin() + 2, n.end() - 4, [](char c) { return (c >= '0' && c <= '9') || c == '.'; });
}

bool is_frame_name(const std::string& n) {  // 000123.png
  return n.size() >= 10 && n.ends_with(".png") &&
         std::all_of(n.begin(), n.end() - 4, [](char c) { return c >= '0' && c <= '9'; });
}

bool is_plot_name(const std::string& n) { return is_run_plot_file(n); }

}  // namespace

bool is_run_plot_file(std::string_view name) {
  return std::find(kRunPlotFiles.begin(), kRunPlotFiles.end(), name) != kRunPlotFiles.end();
}

std::vector<std::string> remove_run_outputs(const fs::path& dir) {
  std::vector<std::string> removed;
  std::error_code ec;
  const auto remove_file = [&](const fs::path& p, const std::string& rel) {
    if (!fs::is_regular_file(fs::symlink_status(p, ec))) return;
    fs::remove(p, ec);
    if (ec) throw std::runtime_error("cannot remove " + p.string() + ": " + ec.message());
    removed.push_back(rel);
  };
  for (const char* name : {"summary.json", "trajectory.csv", "timeseries.csv", "events.csv", "scenario.yaml", "overview.png"}) {
    remove_file(dir / name, name);
  }
  for (const auto& [sub, matches] : {std::pair<const char*, bool (*)(const std::string&)>{"snapshots", is_snapshot_name},
                                     {"frames", is_frame_name},
                                     {"plots", is_plot_name}}) {
    const fs::path d = dir / sub;
    if (!fs::is_directory(fs::symlink_status(d, ec))) continue;
    std::vector<fs::path> ours;
    for (const auto& e : fs::directory_iterator(d, ec)) {
      if (matches(e.path().filename().string())) ours.push_back(e.path());
    }
    std::sort(ours.begin(), ours.end());
    for (const auto& p : ours) remove_file(p, std::string(sub) + "/" + p.filename().string());
    if (fs::is_empty(d, ec)) fs::remove(d, ec);
  }
  return removed;
}

void prepare_run_directory(const fs::path& dir, bool force) {
  check_run_directory(dir, force);
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_empty(dir, ec)) remove_run_outputs(dir);
    return;
  }
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir.string() + ": " + ec.message());
}

fs::path make_staging_directory(const fs::path& dir) {
  const fs::path target = dir.has_filename() ? dir : dir.parent_path();
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string prefix = target.filename().string() + ".tmp.";
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw std::runtime_error("cannot create " + parent.string() + ": " + ec.message());
  // Staging folders left by killed runs: their process is gone.
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string name = e.path().filename().string();
    if (!name.starts_with(prefix)) continue;
    long pid = 0;
    const std::string digits = name.substr(prefix.size());
    const auto [ptr, err] = std::from_chars(digits.data(), digits.data() + digits.size(), pid);
    if (err != std::errc() || ptr != digits.data() + digits.size() || pid <= 0) continue;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code ignored;
      fs::remove_all(e.path(), ignored);
    }
  }
  const fs::path staging = parent / (prefix + std::to_string(::getpid()));
  fs::remove_all(staging, ec);
  fs::create_directory(staging, ec);
  if (ec) throw std::runtime_error("cannot create " + staging.string() + ": " + ec.message());
  return staging;
}

void commit_run_directory(const fs::path& staging, const fs::path& dir, std::vector<std::string>& removed) {
  std::error_code ec;
  const auto rename_or_throw = [](const fs::path& from, const fs::path& to) {
    std::error_code e;
    fs::rename(from, to, e);
    if (e) throw std::runtime_error("cannot rename " + from.string() + " to " + to.string() + ": " + e.message());
  };
  if (fs::exists(dir, ec)) {
    const std::vector<std::string> gone = remove_run_outputs(dir);
    removed.insert(removed.end(), gone.begin(), gone.end());
    if (fs::is_empty(dir, ec)) {
      fs::remove(dir, ec);
      if (ec) throw std::runtime_error("cannot replace " + dir.string() + ": " + ec.message());
    }
  }
  if (!fs::exists(dir, ec)) {
    rename_or_throw(staging, dir);
    return;
  }
  // dir keeps the user's files: move the new outputs in, summary.json (the mark of a complete
  // run) last.
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(staging, ec)) entries.push_back(e.path());
  std::sort(entries.begin(), entries.end(), [](const fs::path& a, const fs::path& b) {
    const bool sa = a.filename() == "summary.json";
    const bool sb = b.filename() == "summary.json";
    return sa != sb ? sb : a < b;
  });
  for (const auto& from : entries) {
    const fs::path to = dir / from.filename();
    if (fs::is_directory(from, ec) && fs::is_directory(to, ec)) {
      for (const auto& f : fs::directory_iterator(from, ec)) rename_or_throw(f.path(), to / f.path().filename());
    } else {
      rename_or_throw(from, to);
    }
  }
  fs::remove_all(staging, ec);
}

std::string format_number(double v) {
  if (!std::isfinite(v)) throw std::runtime_error("refusing to write a non-finite number to a run file");
  if (v == 0.0) return "0";  // also -0
  return controller::shortest_text(v);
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

std::string csv_field(std::string_view text) {
  std::string flat;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\r') continue;
    if (c == '\n') {
      if (i + 1 < text.size()) flat += " | ";
      continue;
    }
    flat.push_back(c);
  }
  if (flat.find_first_of(",\"") == std::string::npos) return flat;
  std::string quoted = "\"";
  for (char c : flat) {
    if (c == '"') quoted.push_back('"');
    quoted.push_back(c);
  }
  quoted.push_back('"');
  return quoted;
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
  write_header(columns);
}

CsvWriter::CsvWriter(std::string& text, const std::vector<std::string>& columns)
    : text_(&text), columns_(columns.size()) {
  write_header(columns);
}

void CsvWriter::write_header(const std::vector<std::string>& columns) {
  std::string header;
  for (std::size_t i = 0; i < columns.size(); ++i) header += (i ? "," : "") + csv_field(columns[i]);
  header.push_back('\n');
  if (file_) out_ << header;
  if (text_) *text_ += header;
}

void CsvWriter::separator() {
  if (field_++ > 0) line_.push_back(',');
}

CsvWriter& CsvWriter::add(double v) {
  separator();
  if (capture_) capture_->values.push_back(v);
  if (writes_text()) line_ += format_number(v);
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
  if (writes_text()) line_ += csv_field(text);
  return *this;
}

void CsvWriter::end_row() {
  if (field_ != columns_) {
    throw std::logic_error("CSV row of " + path_.string() + " has " + std::to_string(field_) + " fields, header has " +
                           std::to_string(columns_));
  }
  line_.push_back('\n');
  if (file_) out_ << line_;
  if (text_) *text_ += line_;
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
