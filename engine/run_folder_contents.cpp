#include "engine/run_folder_contents.hpp"

#include "common/csv_text.hpp"
#include "common/number_text.hpp"
#include "common/text_file.hpp"
#include "controller/controller.hpp"
#include "worlds/scenario_fields.hpp"
#include "worlds/scenario_loader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>
#include <string_view>
#include <system_error>

namespace hybridnav::engine {

namespace fs = std::filesystem;

namespace {

std::optional<double> parse_double(std::string_view text) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc{} || ptr != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<long> parse_integer(std::string_view text) {
  long v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc{} || ptr != end) return std::nullopt;
  return v;
}

std::string read_text_file(const fs::path& path) {
  try {
    return common::read_text_file(path);
  } catch (const common::TextFileError& e) {
    throw RunFolderError(e.what());
  }
}

std::string format_time(double t) {
  std::ostringstream s;
  s << t;
  return s.str();
}

}  // namespace

double interpolate_angle(double a_rad, double b_rad, double t) {
  const double d = std::remainder(b_rad - a_rad, 2.0 * std::numbers::pi);
  return a_rad + t * d;
}

bool RunFolderContents::covers(double t_s) const {
  if (times_s.empty() || !std::isfinite(t_s)) return false;
  const double slack = 1e-9 * std::max(1.0, std::abs(end_s()));
  return t_s >= start_s() - slack && t_s <= end_s() + slack;
}

double RunFolderContents::checked_time(double t_s) const {
  if (!covers(t_s)) {
    // The shortest text that reads back to each value: 5.0000001 must not print as 5.
    const auto text = [](double v) { return common::shortest_text(v); };
    std::ostringstream m;
    m << "time " << text(t_s) << " s is outside the run in " << dir.string() << " (it covers " << text(start_s())
      << " .. " << text(end_s()) << " s)";
    throw RunFolderError(m.str());
  }
  return std::clamp(t_s, start_s(), end_s());
}

RobotSample RunFolderContents::pose_at(std::size_t robot, double t_s) const {
  const double t = std::clamp(t_s, start_s(), end_s());
  const auto it = std::upper_bound(times_s.begin(), times_s.end(), t);
  // it points past the last sample <= t.
  std::size_t k1 = static_cast<std::size_t>(it - times_s.begin());
  if (k1 == 0) return sample(0, robot);
  const std::size_t k0 = k1 - 1;
  if (times_s[k0] == t || k1 == times_s.size()) return sample(k0, robot);
  const RobotSample& a = sample(k0, robot);
  const RobotSample& b = sample(k1, robot);
  const double u = (t - times_s[k0]) / (times_s[k1] - times_s[k0]);
  RobotSample r;
  r.x_m = a.x_m + u * (b.x_m - a.x_m);
  r.y_m = a.y_m + u * (b.y_m - a.y_m);
  r.theta_rad = interpolate_angle(a.theta_rad, b.theta_rad, u);
  if (logged_axle) {
    // The logged offsets P - axle, interpolated: exact at the samples, and P stays ahead of the axle.
    const double ox = (a.x_m - a.axle_x_m) + u * ((b.x_m - b.axle_x_m) - (a.x_m - a.axle_x_m));
    const double oy = (a.y_m - a.axle_y_m) + u * ((b.y_m - b.axle_y_m) - (a.y_m - a.axle_y_m));
    r.axle_x_m = r.x_m - ox;
    r.axle_y_m = r.y_m - oy;
  } else {
    const double L = scenario.robots[robot].lookahead_m;
    r.axle_x_m = r.x_m - L * std::cos(r.theta_rad);
    r.axle_y_m = r.y_m - L * std::sin(r.theta_rad);
  }
  return r;
}

RunFolderContents read_run_folder(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) throw RunFolderError("run folder " + dir.string() + " does not exist");
  if (!fs::is_directory(dir, ec)) throw RunFolderError(dir.string() + " is not a folder (expected a run folder)");
  const fs::path scenario_path = dir / "scenario.yaml";
  const fs::path trajectory_path = dir / "trajectory.csv";
  if (!fs::is_regular_file(scenario_path, ec)) {
    throw RunFolderError(dir.string() + " has no scenario.yaml: is it a run folder written by `hybridnav run`?");
  }
  if (!fs::is_regular_file(trajectory_path, ec)) {
    throw RunFolderError(dir.string() + " has no trajectory.csv: the run wrote no trajectory");
  }

  RunFolderContents log;
  log.dir = dir;
  try {
    log.scenario = worlds::load_scenario_file(scenario_path.string());
  } catch (const worlds::ScenarioError& e) {
    throw RunFolderError(std::string("cannot load the run's scenario: ") + e.what());
  }
  log.robot_count = log.scenario.robots.size();
  const std::size_t n = log.robot_count;

  const std::string text = read_text_file(trajectory_path);
  const std::string file = trajectory_path.string();
  std::string_view rest(text);
  std::size_t line_number = 0;
  auto next_line = [&](std::string_view& line) {
    if (rest.empty()) return false;
    const std::size_t nl = rest.find('\n');
    line = rest.substr(0, nl);
    rest = nl == std::string_view::npos ? std::string_view{} : rest.substr(nl + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++line_number;
    return true;
  };
  auto fail = [&](const std::string& message) -> RunFolderError {
    return RunFolderError(file + ":" + std::to_string(line_number) + ": " + message);
  };

  std::string_view header;
  if (!next_line(header) || header.empty()) {
    throw RunFolderError(file + " is empty: the run wrote no trajectory");
  }
  const std::vector<std::string_view> columns = common::plain_csv_fields(header);
  auto column = [&](std::string_view name) -> long {
    const auto it = std::find(columns.begin(), columns.end(), name);
    return it == columns.end() ? -1 : static_cast<long>(it - columns.begin());
  };
  const long c_t = column("t_s");
  const long c_robot = column("robot");
  const long c_x = column("x_m");
  const long c_y = column("y_m");
  const long c_theta = column("theta_rad");
  const long c_ax = column("axle_x_m");
  const long c_ay = column("axle_y_m");
  for (const auto& [index, name] : {std::pair{c_t, "t_s"}, std::pair{c_robot, "robot"}, std::pair{c_x, "x_m"},
                                    std::pair{c_y, "y_m"}, std::pair{c_theta, "theta_rad"}}) {
    if (index < 0)
      throw fail(std::string("the header has no column '") + name + "' (expected t_s,robot,x_m,y_m,theta_rad,...)");
  }
  log.logged_axle = c_ax >= 0 && c_ay >= 0;

  std::vector<RobotSample> block(n);
  std::vector<char> filled(n, 0);
  std::size_t filled_count = 0;
  double block_t = 0.0;
  bool have_block = false;
  std::size_t block_line = 0;
  auto finish_block = [&]() {
    log.times_s.push_back(block_t);
    log.samples.insert(log.samples.end(), block.begin(), block.end());
    std::fill(filled.begin(), filled.end(), 0);
    filled_count = 0;
  };
  auto missing_robots = [&]() {
    std::string list;
    for (std::size_t i = 0; i < n; ++i) {
      if (!filled[i]) list += (list.empty() ? "" : ", ") + std::to_string(i + 1);
    }
    return list;
  };

  std::string_view line;
  while (next_line(line)) {
    if (line.empty()) {
      if (rest.empty()) break;
      throw fail("empty line");
    }
    const std::vector<std::string_view> fields = common::plain_csv_fields(line);
    if (fields.size() != columns.size()) {
      throw fail("expected " + std::to_string(columns.size()) + " fields, got " + std::to_string(fields.size()));
    }
    auto number = [&](long c, const char* name) {
      const auto v = parse_double(fields[static_cast<std::size_t>(c)]);
      if (!v)
        throw fail(std::string(name) + " '" + std::string(fields[static_cast<std::size_t>(c)]) +
                   "' is not a finite number");
      return *v;
    };
    const double t = number(c_t, "t_s");
    const auto robot = parse_integer(fields[static_cast<std::size_t>(c_robot)]);
    if (!robot || *robot < 1 || static_cast<std::size_t>(*robot) > n) {
      throw fail("robot '" + std::string(fields[static_cast<std::size_t>(c_robot)]) +
                 "' is not a robot of the scenario (1.." + std::to_string(n) + ")");
    }
    const std::size_t i = static_cast<std::size_t>(*robot - 1);
    if (!have_block || t != block_t) {
      if (have_block) {
        if (t < block_t) throw fail("time " + format_time(t) + " s comes after " + format_time(block_t) + " s");
        if (filled_count != n) {
          throw RunFolderError(file + ":" + std::to_string(block_line) + ": time " + format_time(block_t) +
                               " s has no rows for robot(s) " + missing_robots());
        }
        finish_block();
      }
      have_block = true;
      block_t = t;
      block_line = line_number;
    }
    if (filled[i]) throw fail("robot " + std::to_string(i + 1) + " appears twice at t = " + format_time(t) + " s");
    RobotSample& s = block[i];
    s.x_m = number(c_x, "x_m");
    s.y_m = number(c_y, "y_m");
    s.theta_rad = number(c_theta, "theta_rad");
    if (log.logged_axle) {
      s.axle_x_m = number(c_ax, "axle_x_m");
      s.axle_y_m = number(c_ay, "axle_y_m");
    } else {
      const double L = log.scenario.robots[i].lookahead_m;
      s.axle_x_m = s.x_m - L * std::cos(s.theta_rad);
      s.axle_y_m = s.y_m - L * std::sin(s.theta_rad);
    }
    filled[i] = 1;
    ++filled_count;
  }
  if (have_block) {
    if (filled_count == n) {
      finish_block();
    } else if (!log.times_s.empty()) {
      log.notes.push_back("the last rows of " + file + " (t = " + format_time(block_t) + " s) lack robot(s) " +
                          missing_robots() + ": that time is left out");
    } else {
      throw RunFolderError(file + ":" + std::to_string(block_line) + ": time " + format_time(block_t) +
                           " s has no rows for robot(s) " + missing_robots());
    }
  }
  if (log.times_s.empty()) throw RunFolderError(file + " has a header but no samples: the run wrote no trajectory");
  return log;
}

std::string controller_label(const RunFolderContents& log) {
  const auto& c = log.scenario.controller;
  std::string label(controller::to_string(c.type));
  if (c.type == controller::ControllerType::BarrierCertificate &&
      c.barrier_certificate.pipeline != controller::BarrierPipeline::Hybridnav) {
    label += " (" + std::string(worlds::name_of(c.barrier_certificate.pipeline)) + ")";
  }
  return label;
}

}  // namespace hybridnav::engine
