#include "engine/run_comparison.hpp"

#include "common/number_text.hpp"
#include "engine/run_folder_contents.hpp"
#include "engine/run_summary.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace hybridnav::engine {

namespace {

using common::significant_text;

// summary.json read strictly through its table, as JSON for the rows below.
nlohmann::json read_summary(const std::filesystem::path& dir) {
  try {
    return to_json(read_run_summary(dir / "summary.json"));
  } catch (const std::exception& e) {
    throw RunFolderError(e.what());
  }
}

// t_s and V of timeseries.csv (empty when absent).
void read_v(const std::filesystem::path& dir, std::vector<double>& t, std::vector<double>& v) {
  std::ifstream in(dir / "timeseries.csv");
  std::string line;
  if (!in || !std::getline(in, line)) return;
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) header.push_back(c);
  const auto it = std::find(header.begin(), header.end(), "V");
  if (header.empty() || header[0] != "t_s" || it == header.end()) return;
  const std::size_t col = static_cast<std::size_t>(it - header.begin());
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string field;
    double tv = 0, vv = 0;
    for (std::size_t c = 0; std::getline(ls, field, ','); ++c) {
      if (c == 0) tv = std::strtod(field.c_str(), nullptr);
      if (c == col) vv = std::strtod(field.c_str(), nullptr);
    }
    t.push_back(tv);
    v.push_back(vv);
  }
}

// The value of series (t, v) at time x: the last sample at or before x.
double sample_at(const std::vector<double>& t, const std::vector<double>& v, double x) {
  if (t.empty()) return std::nan("");
  auto it = std::upper_bound(t.begin(), t.end(), x + 1e-9);
  if (it == t.begin()) return v.front();
  return v[static_cast<std::size_t>(it - t.begin()) - 1];
}

std::string text(const nlohmann::json& j, const char* key, int digits = 4) {
  if (!j.contains(key) || j[key].is_null()) return "-";
  const auto& v = j[key];
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number()) return significant_text(v.get<double>(), digits);
  if (v.is_string()) return v.get<std::string>();
  if (v.is_array()) {
    std::string s;
    for (const auto& e : v)
      s += (s.empty() ? "" : " ") + (e.is_number() ? significant_text(e.get<double>(), 3) : e.dump());
    return s;
  }
  return v.dump();
}

}  // namespace

std::string compare_runs_table(const std::filesystem::path& a_dir, const std::filesystem::path& b_dir) {
  const RunFolderContents a = read_run_folder(a_dir);
  const RunFolderContents b = read_run_folder(b_dir);
  if (a.robot_count != b.robot_count) {
    throw std::runtime_error(a_dir.string() + " has " + std::to_string(a.robot_count) + " robots and " +
                             b_dir.string() + " " + std::to_string(b.robot_count) +
                             ": only runs of one scenario compare");
  }
  const nlohmann::json sa = read_summary(a_dir), sb = read_summary(b_dir);
  std::vector<double> ta, va, tb, vb;
  read_v(a_dir, ta, va);
  read_v(b_dir, tb, vb);

  std::vector<std::vector<std::string>> rows;
  const auto row = [&](std::string name, std::string x, std::string y) {
    rows.push_back({std::move(name), std::move(x), std::move(y)});
  };
  row("", a_dir.filename().string(), b_dir.filename().string());
  // An imported run (hybridnav import) says so in its events.
  const auto source = [](const nlohmann::json& s, const std::filesystem::path& dir) {
    std::ifstream events(dir / "events.csv");
    for (std::string line; std::getline(events, line);) {
      if (line.find(",imported,") != std::string::npos) return std::string("imported (Robotarium poses)");
    }
    return s.value("mode", std::string("?")) +
           (s.contains("kinematic_integrator") ? " (" + s.value("kinematic_integrator", std::string()) + ")" : "");
  };
  row("mode", source(sa, a_dir), source(sb, b_dir));
  row("controller", text(sa, "controller"), text(sb, "controller"));
  row("simulated time (s)", text(sa, "sim_time_s"), text(sb, "sim_time_s"));
  row("status", text(sa, "status"), text(sb, "status"));
  row("jumps of k", text(sa, "jump_count"), text(sb, "jump_count"));
  row("final V", text(sa, "final_V"), text(sb, "final_V"));
  row("converged", text(sa, "converged"), text(sb, "converged"));
  row("time to converge (s)", text(sa, "time_to_converge_s"), text(sb, "time_to_converge_s"));
  row("least pair distance (m)", text(sa, "min_pair_distance_m"), text(sb, "min_pair_distance_m"));
  row("least obstacle clearance (m)", text(sa, "min_obstacle_clearance_m"), text(sb, "min_obstacle_clearance_m"));
  row("collisions", text(sa, "collisions"), text(sb, "collisions"));
  row("mean speed (m/s)", text(sa, "mean_speed_mps"), text(sb, "mean_speed_mps"));
  row("laps per robot", text(sa, "laps"), text(sb, "laps"));
  row("laps per minute", text(sa, "laps_per_minute"), text(sb, "laps_per_minute"));

  // The distance between the two runs' P, robot by robot, over the common time.
  const double t0 = std::max(a.start_s(), b.start_s()), t1 = std::min(a.end_s(), b.end_s());
  std::ostringstream out;
  if (t1 >= t0) {
    double max_gap = 0.0, sum_gap = 0.0, max_at = t0;
    std::size_t count = 0;
    for (double t : a.times_s) {
      if (t < t0 - 1e-9 || t > t1 + 1e-9) continue;
      double gap = 0.0;
      for (std::size_t i = 0; i < a.robot_count; ++i) {
        const RobotSample pa = a.pose_at(i, t), pb = b.pose_at(i, t);
        gap = std::max(gap, std::hypot(pa.x_m - pb.x_m, pa.y_m - pb.y_m));
      }
      if (gap > max_gap) {
        max_gap = gap;
        max_at = t;
      }
      sum_gap += gap;
      ++count;
    }
    row("path distance: largest (m)", significant_text(max_gap, 3) + " at t = " + significant_text(max_at, 4) + " s",
        "");
    row("path distance: mean (m)", significant_text(count ? sum_gap / static_cast<double>(count) : 0.0, 3), "");
    for (double frac : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      const double t = t0 + frac * (t1 - t0);
      double gap = 0.0;
      for (std::size_t i = 0; i < a.robot_count; ++i) {
        const RobotSample pa = a.pose_at(i, t), pb = b.pose_at(i, t);
        gap = std::max(gap, std::hypot(pa.x_m - pb.x_m, pa.y_m - pb.y_m));
      }
      const std::string at = "t = " + significant_text(t, 4) + " s";
      row("V at " + at, significant_text(sample_at(ta, va, t), 4), significant_text(sample_at(tb, vb, t), 4));
      row("path distance at " + at + " (m)", significant_text(gap, 3), "");
    }
  }
  std::size_t w0 = 0, w1 = 0;
  for (const auto& r : rows) {
    w0 = std::max(w0, r[0].size());
    w1 = std::max(w1, r[1].size());
  }
  for (const auto& r : rows) {
    out << r[0] << std::string(w0 - r[0].size() + 2, ' ') << r[1];
    if (!r[2].empty()) out << std::string(w1 - r[1].size() + 2, ' ') << r[2];
    out << "\n";
  }
  return out.str();
}

}  // namespace hybridnav::engine
