#include "engine/robotarium_import.hpp"

#include "controller/robotarium.hpp"
#include "engine/controller_events.hpp"
#include "engine/kinematic_loop.hpp"
#include "engine/run_folder.hpp"
#include "engine/run_output.hpp"
#include "engine/run_record.hpp"
#include "engine/tick_clock.hpp"
#include "engine/time_series_log.hpp"
#include "worlds/scenario_loader.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace hybridnav::engine {

namespace {

[[noreturn]] void bad(const std::filesystem::path& p, const std::string& what) {
  throw std::runtime_error(p.string() + ": " + what);
}

// The value of key in a .npy header dict ("'descr': '<f8', 'fortran_order': False, 'shape': (3, 4), }").
std::string header_value(const std::string& header, const std::string& key, const std::filesystem::path& p) {
  const std::size_t k = header.find("'" + key + "'");
  if (k == std::string::npos) bad(p, "not a .npy file written by np.save (no '" + key + "' in its header)");
  std::size_t v = header.find(':', k);
  if (v == std::string::npos) bad(p, "a malformed .npy header");
  ++v;
  while (v < header.size() && header[v] == ' ') ++v;
  std::size_t end = v;
  if (v < header.size() && header[v] == '(') {
    end = header.find(')', v);
    if (end == std::string::npos) bad(p, "a malformed .npy header");
    return header.substr(v, end - v + 1);
  }
  while (end < header.size() && header[end] != ',' && header[end] != '}') ++end;
  return header.substr(v, end - v);
}

std::vector<std::size_t> parse_shape(const std::string& text, const std::filesystem::path& p) {
  std::vector<std::size_t> shape;
  std::size_t i = 1;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == ',')) ++i;
    if (i >= text.size() || text[i] == ')') break;
    std::size_t j = i;
    while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) ++j;
    if (j == i) bad(p, "a malformed shape " + text);
    shape.push_back(std::stoull(text.substr(i, j - i)));
    i = j;
  }
  return shape;
}

}  // namespace

RobotariumPoses read_robotarium_poses(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) bad(path, "cannot be read");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0) bad(path, "not a .npy file (np.save's format)");
  const unsigned major = static_cast<unsigned char>(bytes[6]);
  std::size_t header_len = 0, offset = 0;
  if (major == 1) {
    header_len =
        static_cast<unsigned char>(bytes[8]) | (static_cast<std::size_t>(static_cast<unsigned char>(bytes[9])) << 8);
    offset = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) bad(path, "a truncated .npy header");
    for (int b = 0; b < 4; ++b)
      header_len |= static_cast<std::size_t>(static_cast<unsigned char>(bytes[8 + b])) << (8 * b);
    offset = 12;
  } else {
    bad(path, "a .npy format version " + std::to_string(major) + " this reader does not know");
  }
  if (bytes.size() < offset + header_len) bad(path, "a truncated .npy header");
  const std::string header = bytes.substr(offset, header_len);
  const std::string descr = header_value(header, "descr", path);
  const bool little = descr == "'<f8'" || (descr == "'=f8'" && std::endian::native == std::endian::little);
  const bool big = descr == "'>f8'" || (descr == "'=f8'" && std::endian::native == std::endian::big);
  if (!little && !big) bad(path, "holds " + descr + ", not float64 poses ('<f8')");
  const bool fortran = header_value(header, "fortran_order", path) == "True";
  std::vector<std::size_t> shape = parse_shape(header_value(header, "shape", path), path);
  if (shape.size() == 2) shape.insert(shape.begin(), 1);
  if (shape.size() != 3 || shape[1] != 3 || shape[2] == 0) {
    bad(path,
        "poses must have the shape (samples, 3, robots) of hybridnav_poses.npy (or (3, robots) of one get_poses())");
  }
  RobotariumPoses r;
  r.samples = shape[0];
  r.robots = shape[2];
  const std::size_t count = r.samples * 3 * r.robots;
  const std::size_t data = offset + header_len;
  if (bytes.size() < data + 8 * count)
    bad(path, "is truncated: the data end before " + std::to_string(count) + " numbers");
  r.values.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    unsigned char b[8];
    std::memcpy(b, bytes.data() + data + 8 * k, 8);
    if (big != (std::endian::native == std::endian::big)) std::reverse(b, b + 8);
    double v;
    std::memcpy(&v, b, 8);
    // C order is [sample][row][robot]; Fortran order runs the first index fastest.
    std::size_t dest = k;
    if (fortran) {
      const std::size_t s = k % r.samples, row = (k / r.samples) % 3, robot = k / (r.samples * 3);
      dest = (s * 3 + row) * r.robots + robot;
    }
    r.values[dest] = v;
  }
  return r;
}

RunResult import_robotarium(const worlds::Scenario& s, const ControllerSetup& setup, const RobotariumPoses& poses,
                            const RunSettings& settings, const std::string& source) {
  namespace fs = std::filesystem;
  const std::size_t n = s.robots.size();
  if (poses.robots != n) {
    throw std::runtime_error(source + " holds poses of " + std::to_string(poses.robots) + " robots; the scenario has " +
                             std::to_string(n));
  }
  // Whole samples only: a run cut short leaves NaN rows (the exported script's memmap).
  std::size_t samples = 0;
  while (samples < poses.samples) {
    bool finite = true;
    for (std::size_t k = 0; k < 3 * n; ++k) finite = finite && std::isfinite(poses.values[samples * 3 * n + k]);
    if (!finite) break;
    ++samples;
  }
  if (samples == 0) throw std::runtime_error(source + " holds no complete sample of poses");

  const bool files = !settings.out_dir.empty();
  const auto file = [&](const char* name) { return files ? settings.out_dir / name : fs::path(); };
  begin_run_folder(settings.out_dir, settings.force, s);
  RunResult result;
  std::vector<RunEvent>& events = result.events;
  events = initial_run_events(s, setup);
  events.push_back({0.0, "imported",
                    "Robotarium poses from " + source + ": " + std::to_string(samples) +
                        " samples every 0.033 s; V, log b, k and the distances recomputed on them"});
  if (samples < poses.samples) {
    events.push_back({TickClock(s).time_s(samples - 1), "warning",
                      "the data end here: " + std::to_string(poses.samples - samples) + " samples without poses"});
  }
  RunMetrics metrics(s, *setup.model);
  metrics.record_series(settings.series);
  RunSummary& summary = result.summary;
  const auto start = std::chrono::steady_clock::now();
  const controller::Controller& ctrl = *setup.controller;
  ControllerEvents tracker(ctrl);
  controller::ControllerState state = ctrl.initial_state();
  controller::ControllerCommand cmd = ctrl.make_command();
  const auto scratch = ctrl.make_scratch();
  const TickClock clock(s);
  const std::uint64_t last = samples - 1;  // the data's final tick (the scenario's, unless cut short)
  std::vector<double> x(2 * n), theta(n);
  double sim_time = 0.0;
  {
    CsvWriter traj(file("trajectory.csv"), kinematic_trajectory_columns(), settings.trajectory);
    TimeSeriesLog series(s, ctrl, RunMode::Kinematic, file("timeseries.csv"), settings.timeseries);
    try {
      for (std::uint64_t tick = 0; tick <= last; ++tick) {
        const double t = clock.time_s(tick);
        for (std::size_t i = 0; i < n; ++i) {
          const double L = s.robots[i].lookahead_m;
          theta[i] = poses.at(tick, 2, i);
          x[2 * i] = poses.at(tick, 0, i) + L * std::cos(theta[i]);
          x[2 * i + 1] = poses.at(tick, 1, i) + L * std::sin(theta[i]);
        }
        metrics.observe(t, x, events);
        if (tick < last) {
          // The exported script's tick on the measured poses: the command it sent (thresholded by rps).
          ctrl.step(state, controller::ControllerObservation{t, x, theta}, state, cmd, *scratch);
          tracker.record(t, cmd, state, metrics, events);
          for (std::size_t i = 0; i < n; ++i) cmd.unicycle[i] = controller::robotarium_threshold(cmd.unicycle[i]);
        }
        if (clock.is_output_tick(tick) || tick == last) {
          for (std::size_t i = 0; i < n; ++i) {
            traj.add(t)
                .add(i + 1)
                .add(x[2 * i])
                .add(x[2 * i + 1])
                .add(theta[i])
                .add(cmd.unicycle[i].v_mps)
                .add(cmd.unicycle[i].omega_radps);
            traj.end_row();
          }
          series.write_row({t, metrics.last_V(), &cmd.field, state.k, &cmd, {}}, metrics, x);
        }
        sim_time = t;
      }
      result.ok = true;
    } catch (const common::OutputError&) {
      traj.close();
      series.close();
      throw;
    } catch (const std::exception& e) {
      result.error = e.what();
    }
    traj.close();
    series.close();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  tracker.write_summary(summary);
  summary.kinematic_integrator = "robotarium";
  summary.control_ticks = last;
  finish_run_events(events, s, metrics, result.error, sim_time);
  finish_run_summary(summary, s, setup, RunMode::Kinematic, metrics, result.error, sim_time, wall,
                     settings.scenario_path);
  if (!files) return result;
  write_events(settings.out_dir / "events.csv", events);
  write_file_atomically(settings.out_dir / "summary.json", summary_text(summary));
  return result;
}

}  // namespace hybridnav::engine
