#include "engine/run_folder.hpp"

#include "common/file_output.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <system_error>

namespace hybridnav::engine {

namespace fs = std::filesystem;

namespace {

const char* const kRunFiles[] = {"summary.json",  "trajectory.csv", "timeseries.csv", "events.csv",
                                 "scenario.yaml", "run.json",       "overview.png"};

bool is_snapshot_name(const std::string& n) {  // t_012.50.png
  return n.size() > 6 && n.starts_with("t_") && n.ends_with(".png") &&
         std::all_of(n.begin() + 2, n.end() - 4, [](char c) { return (c >= '0' && c <= '9') || c == '.'; });
}

bool is_frame_name(const std::string& n) {  // 000123.png
  return n.size() >= 10 && n.ends_with(".png") &&
         std::all_of(n.begin(), n.end() - 4, [](char c) { return c >= '0' && c <= '9'; });
}

bool is_plot_name(const std::string& n) { return is_run_plot_file(n); }

using NameTest = bool (*)(const std::string&);
const std::pair<const char*, NameTest> kRunSubfolders[] = {
    {"snapshots", is_snapshot_name}, {"frames", is_frame_name}, {"plots", is_plot_name}};

// The paths (relative to dir) of the run outputs in dir, subfolders' files included.
std::vector<std::string> run_output_names(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const char* name : kRunFiles) {
    if (fs::is_regular_file(fs::symlink_status(dir / name, ec))) names.emplace_back(name);
  }
  for (const auto& [sub, matches] : kRunSubfolders) {
    const fs::path d = dir / sub;
    if (!fs::is_directory(fs::symlink_status(d, ec))) continue;
    std::vector<std::string> ours;
    for (const auto& e : fs::directory_iterator(d, ec)) {
      const std::string n = e.path().filename().string();
      if (matches(n) && fs::is_regular_file(e.symlink_status(ec))) ours.push_back(std::string(sub) + "/" + n);
    }
    std::sort(ours.begin(), ours.end());
    names.insert(names.end(), ours.begin(), ours.end());
  }
  return names;
}

void remove_or_throw(const fs::path& p) {
  std::error_code ec;
  fs::remove(p, ec);
  if (ec) throw common::OutputError("remove", p, ec.value());
}

// A folder is followed when --out is a symlink to one; anything else a link points to is refused.
fs::path resolve_out(const fs::path& out) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(out, ec);
  if (!fs::is_symlink(st)) return out;
  const fs::path target = fs::canonical(out, ec);
  if (ec || !fs::is_directory(target, ec)) {
    throw RunFolderRefused("--out " + out.string() + " is a symbolic link to " + fs::read_symlink(out, ec).string() +
                           ", which is not a folder");
  }
  return target;
}

}  // namespace

bool is_run_plot_file(std::string_view name) {
  return std::find(kRunPlotFiles.begin(), kRunPlotFiles.end(), name) != kRunPlotFiles.end();
}

bool is_hybridnav_run_folder(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(fs::symlink_status(dir / kRunMarkerFile, ec));
}

bool is_hybridnav_staging(const fs::path& dir) {
  if (is_hybridnav_run_folder(dir)) return true;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.path().filename().string().starts_with(std::string(kRunMarkerFile) + ".tmp.")) return false;
  }
  return !ec;
}

void write_run_marker(const fs::path& dir) {
  common::write_file_atomically(dir / kRunMarkerFile,
                                "A run folder made by hybridnav (docs/outputs.md). --force and resumed sweeps replace\n"
                                "only the files hybridnav wrote here; anything else of yours stays.\n");
}

std::vector<std::string> foreign_entries(const fs::path& dir) {
  std::vector<std::string> foreign;
  std::error_code ec;
  const std::vector<std::string> ours = run_output_names(dir);
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n == kRunMarkerFile || std::find(ours.begin(), ours.end(), n) != ours.end()) continue;
    const auto sub =
        std::find_if(std::begin(kRunSubfolders), std::end(kRunSubfolders), [&](const auto& s) { return n == s.first; });
    if (sub != std::end(kRunSubfolders) && fs::is_directory(e.symlink_status(ec))) {
      for (const auto& f : fs::directory_iterator(e.path(), ec)) {
        const std::string rel = n + "/" + f.path().filename().string();
        if (std::find(ours.begin(), ours.end(), rel) == ours.end()) foreign.push_back(rel);
      }
      continue;
    }
    foreign.push_back(n);
  }
  std::sort(foreign.begin(), foreign.end());
  return foreign;
}

void check_run_directory(const fs::path& dir, bool force) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (!fs::exists(st)) return;
  if (!fs::is_directory(fs::status(dir, ec)))
    throw RunFolderRefused("--out " + dir.string() + " exists and is not a folder");
  if (fs::is_empty(dir, ec)) return;
  if (!force) throw RunFolderRefused("--out " + dir.string() + " is not empty; choose another folder or pass --force");
  if (is_hybridnav_run_folder(dir)) return;
  const std::vector<std::string> clash = run_output_names(dir);
  if (clash.empty()) return;  // the run's files go in beside the user's
  std::string list;
  for (std::size_t i = 0; i < clash.size() && i < 6; ++i) list += (i ? ", " : "") + clash[i];
  if (clash.size() > 6) list += ", ...";
  throw RunFolderRefused("--out " + dir.string() + " was not made by hybridnav (it has no " +
                         std::string(kRunMarkerFile) + "), so --force replaces nothing in it: it holds " + list +
                         ". Nothing was changed; choose another folder or move those files away");
}

void prepare_run_directory(const fs::path& dir, bool force) {
  check_run_directory(dir, force);
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    remove_run_outputs(dir);
  } else {
    fs::create_directories(dir, ec);
    if (ec) throw common::OutputError("create", dir, ec.value());
  }
  write_run_marker(dir);
}

std::vector<std::string> remove_run_outputs(const fs::path& dir) {
  std::vector<std::string> removed;
  if (!is_hybridnav_run_folder(dir)) return removed;
  std::error_code ec;
  for (const std::string& rel : run_output_names(dir)) {
    remove_or_throw(dir / rel);
    removed.push_back(rel);
  }
  for (const auto& [sub, matches] : kRunSubfolders) {
    (void)matches;
    const fs::path d = dir / sub;
    if (fs::is_directory(fs::symlink_status(d, ec)) && fs::is_empty(d, ec)) fs::remove(d, ec);
  }
  remove_or_throw(dir / kRunMarkerFile);
  return removed;
}

fs::path make_staging_directory(const fs::path& dir) {
  const fs::path target = dir.has_filename() ? dir : dir.parent_path();
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string prefix = target.filename().string() + ".tmp.";
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw common::OutputError("create", parent, ec.value());
  // Staging folders left by killed runs: their process is gone, and hybridnav made them.
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string name = e.path().filename().string();
    if (!name.starts_with(prefix)) continue;
    long pid = 0;
    const std::string digits = name.substr(prefix.size());
    const auto [ptr, err] = std::from_chars(digits.data(), digits.data() + digits.size(), pid);
    if (err != std::errc() || ptr != digits.data() + digits.size() || pid <= 0) continue;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH && is_hybridnav_staging(e.path())) {
      std::error_code ignored;
      fs::remove_all(e.path(), ignored);
    }
  }
  const fs::path staging = parent / (prefix + std::to_string(::getpid()));
  if (fs::exists(fs::symlink_status(staging, ec))) {
    if (!is_hybridnav_staging(staging)) {
      throw RunFolderRefused(staging.string() + " exists and was not made by hybridnav; move it away");
    }
    fs::remove_all(staging, ec);
  }
  fs::create_directory(staging, ec);
  if (ec) throw common::OutputError("create", staging, ec.value());
  try {
    write_run_marker(staging);
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  return staging;
}

namespace {

// Every file below folder, relative to it ("summary.json", "snapshots/t_1.00.png"), one level of
// subfolders deep as a run folder has.
std::vector<std::string> files_below(const fs::path& folder) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    const std::string n = e.path().filename().string();
    if (fs::is_directory(e.symlink_status(ec))) {
      for (const auto& f : fs::directory_iterator(e.path(), ec))
        files.push_back(n + "/" + f.path().filename().string());
    } else {
      files.push_back(n);
    }
  }
  return files;
}

// Moves from/rel to to/rel, creating the subfolder.
void move_entry(const fs::path& from, const fs::path& to, const std::string& rel) {
  const fs::path target = to / rel;
  std::error_code ec;
  if (target.parent_path() != to && !fs::is_directory(target.parent_path(), ec)) {
    fs::create_directory(target.parent_path(), ec);
    if (ec) throw common::OutputError("create", target.parent_path(), ec.value());
  }
  common::rename_file(from / rel, target);
}

}  // namespace

void commit_run_directory(const fs::path& staging, const fs::path& dir, std::vector<std::string>& removed,
                          std::string_view last_file) {
  std::error_code ec;
  for (const auto& [sub, matches] : kRunSubfolders) {
    (void)matches;
    if (fs::is_directory(staging / sub, ec)) common::sync_folder(staging / sub);
  }
  common::sync_folder(staging);
  const fs::path parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
  const bool exists = fs::exists(fs::symlink_status(dir, ec));
  const bool ours = exists && is_hybridnav_run_folder(dir);
  if (exists && !ours && fs::is_empty(dir, ec)) {
    fs::remove(dir, ec);  // an empty folder is nobody's work
    if (ec) throw common::OutputError("replace", dir, ec.value());
  }
  if (!fs::exists(fs::symlink_status(dir, ec))) {
    common::rename_without_replacing(staging, dir);
    common::sync_folder(parent);
    return;
  }
  const fs::path trash = parent / (dir.filename().string() + ".old." + std::to_string(::getpid()));
  if (ours && foreign_entries(dir).empty()) {
    // Only a previous run there: swap the folders, so that a failure keeps the old run whole.
    common::rename_without_replacing(dir, trash);
    try {
      common::rename_without_replacing(staging, dir);
    } catch (...) {
      std::error_code ignored;
      fs::rename(trash, dir, ignored);
      throw;
    }
    common::sync_folder(parent);
    const std::vector<std::string> gone = run_output_names(trash);
    removed.insert(removed.end(), gone.begin(), gone.end());
    fs::remove_all(trash, ec);
    return;
  }
  // dir keeps the user's files: the previous outputs go aside, the new ones move in (the marker
  // first, last_file, the mark of a complete run, last); on failure both moves are undone.
  const std::vector<std::string> old = ours ? run_output_names(dir) : std::vector<std::string>{};
  std::vector<std::string> fresh = files_below(staging);
  const auto rank = [&](const std::string& rel) { return rel == kRunMarkerFile ? 0 : rel == last_file ? 2 : 1; };
  std::sort(fresh.begin(), fresh.end(),
            [&](const std::string& a, const std::string& b) { return rank(a) != rank(b) ? rank(a) < rank(b) : a < b; });
  std::vector<std::string> moved_old, moved_new;
  try {
    if (!old.empty()) {
      fs::create_directory(trash, ec);
      if (ec) throw common::OutputError("create", trash, ec.value());
    }
    for (const auto& rel : old) {
      move_entry(dir, trash, rel);
      moved_old.push_back(rel);
    }
    for (const auto& rel : fresh) {
      move_entry(staging, dir, rel);
      moved_new.push_back(rel);
    }
    common::sync_folder(dir);
  } catch (...) {
    std::error_code ignored;
    for (auto it = moved_new.rbegin(); it != moved_new.rend(); ++it) {
      if (ours && *it == kRunMarkerFile) continue;  // dir's own marker was replaced by an equal one
      fs::create_directories((staging / *it).parent_path(), ignored);
      fs::rename(dir / *it, staging / *it, ignored);
    }
    for (auto it = moved_old.rbegin(); it != moved_old.rend(); ++it) fs::rename(trash / *it, dir / *it, ignored);
    fs::remove_all(trash, ignored);
    throw;
  }
  removed.insert(removed.end(), old.begin(), old.end());
  fs::remove_all(trash, ec);
  for (const auto& [sub, matches] : kRunSubfolders) {
    (void)matches;
    if (fs::is_directory(dir / sub, ec) && fs::is_empty(dir / sub, ec)) fs::remove(dir / sub, ec);
  }
  fs::remove_all(staging, ec);
}

StagedRunFolder::StagedRunFolder(const fs::path& out, bool force) : out_(resolve_out(out)) {
  const fs::path parent = common::FolderLock::lock_file(out_).parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw common::OutputError("create", parent, ec.value());
  lock_ = common::FolderLock(out_);
  check_run_directory(out_, force);
  staging_ = make_staging_directory(out_);
}

StagedRunFolder::~StagedRunFolder() {
  if (committed_ || keep_ || staging_.empty()) return;
  std::error_code ignored;
  fs::remove_all(staging_, ignored);
}

std::vector<std::string> StagedRunFolder::commit() {
  std::vector<std::string> removed;
  commit_run_directory(staging_, out_, removed);
  committed_ = true;
  return removed;
}

}  // namespace hybridnav::engine
