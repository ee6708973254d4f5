#include "pictures/run_plots.hpp"

#include "pictures/run_pictures.hpp"

#include "common/csv_text.hpp"
#include "controller/controller.hpp"
#include "engine/run_folder.hpp"
#include "engine/run_output.hpp"
#include "render/palette.hpp"
#include "render/png_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

namespace hybridnav::pictures {

namespace fs = std::filesystem;
namespace r = hybridnav::render;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double to_number(std::string_view text) {
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  return ec == std::errc{} && ptr == text.data() + text.size() && std::isfinite(v) ? v : kNaN;
}

// One series of a run: x, y, its name, the run's colour; dashes tell runs apart in print.
r::PlotSeries line(std::string name, std::vector<double> x, std::vector<double> y, std::size_t colour) {
  r::PlotSeries s;
  s.name = std::move(name);
  s.x = std::move(x);
  s.y = std::move(y);
  s.color = r::robot_color(colour);
  s.marker = r::MarkerShape::None;
  s.line_width_px = 2.0;
  return s;
}

std::string title_of(const std::vector<RunSeries>& runs, const std::string& what) {
  std::set<std::string> scenarios;
  for (const auto& run : runs) scenarios.insert(run.log.scenario.name);
  std::string head = scenarios.size() == 1 ? *scenarios.begin() : std::string("several scenarios");
  if (runs.size() == 1) head += " \u00b7 " + runs.front().label;
  return head + ": " + what;
}

// Per robot: max(|left|, |right|) of the wheel speeds (rad/s) at each trajectory time; kinematic
// runs' wheel speeds follow from (v, w), the wheel radius and the axle.
std::vector<std::vector<double>> wheel_speeds(const RunSeries& run, std::vector<double>& times) {
  const CsvTable& t = run.trajectory;
  const std::size_t n = run.log.robot_count;
  const auto& time = t.column("t_s");
  const auto& robot = t.column("robot");
  const bool logged = t.has("wheel_left_radps");
  std::vector<std::vector<double>> out(n);
  times.clear();
  for (std::size_t row = 0; row < t.rows(); ++row) {
    const auto i = static_cast<std::size_t>(robot[row] - 1.0);
    if (!(i < n)) continue;
    if (i == 0) times.push_back(time[row]);
    double w = kNaN;
    if (logged) {
      w = std::max(std::abs(t.column("wheel_left_radps")[row]), std::abs(t.column("wheel_right_radps")[row]));
    } else {
      const auto& body = run.log.scenario.robots[i].body;
      const double v = t.column("v_mps")[row], om = t.column("omega_radps")[row];
      const double half = 0.5 * om * body.axle_length_m;
      w = std::max(std::abs(v - half), std::abs(v + half)) / body.wheel_radius_m;
    }
    out[i].push_back(w);
  }
  for (auto& v : out) v.resize(times.size(), kNaN);
  return out;
}

}  // namespace

const std::vector<double>& CsvTable::column(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) throw PictureInputError(path.string() + " has no column '" + name + "'");
  const auto c = static_cast<std::size_t>(it - columns.begin());
  if (c < not_numbers.size() && !not_numbers[c].empty()) {
    throw PictureInputError(path.string() + ":" + not_numbers[c] + " in column '" + name + "' is not a finite number");
  }
  return values[c];
}

bool CsvTable::has(const std::string& name) const {
  return std::find(columns.begin(), columns.end(), name) != columns.end();
}

CsvTable read_csv_table(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw PictureInputError("cannot read " + path.string());
  CsvTable t;
  t.path = path;
  std::string line;
  if (!std::getline(in, line) || line.empty()) throw PictureInputError(path.string() + " is empty (no header line)");
  if (line.back() == '\r') line.pop_back();
  for (const std::string_view name : common::plain_csv_fields(line)) t.columns.emplace_back(name);
  t.values.assign(t.columns.size(), {});
  t.not_numbers.assign(t.columns.size(), {});
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();  // as read_run_folder reads trajectory.csv
    if (line.empty()) continue;
    const std::vector<std::string_view> fields = common::plain_csv_fields(line);
    const std::size_t field = fields.size();
    for (std::size_t c = 0; c < std::min(field, t.columns.size()); ++c) {
      const std::string_view text = fields[c];
      const double v = to_number(text);
      t.values[c].push_back(v);
      if (std::isnan(v) && !text.empty() && t.not_numbers[c].empty()) {
        t.not_numbers[c] = std::to_string(line_no) + ": '" + std::string(text.substr(0, 40)) + "'";
      }
    }
    if (field != t.columns.size()) {
      // A run cut short while writing: drop the partial last line, refuse anything else.
      if (in.peek() == std::char_traits<char>::eof()) {
        for (std::size_t c = 0; c < std::min(field, t.columns.size()); ++c) {
          t.values[c].pop_back();
          if (t.not_numbers[c].starts_with(std::to_string(line_no) + ":")) t.not_numbers[c].clear();
        }
        break;
      }
      throw PictureInputError(path.string() + ":" + std::to_string(line_no) + ": expected " +
                              std::to_string(t.columns.size()) + " fields, got " + std::to_string(field));
    }
  }
  return t;
}

std::vector<RunSeries> read_run_series(const std::vector<fs::path>& dirs) {
  std::vector<RunSeries> runs;
  std::map<std::string, int> controller_count;
  for (const auto& dir : dirs) {
    RunSeries run;
    run.log = engine::read_run_folder(dir);
    const fs::path ts = dir / "timeseries.csv";
    if (!fs::exists(ts)) {
      throw PictureInputError(ts.string() +
                              " does not exist: the run was made before timeseries.csv was written; "
                              "run it again with hybridnav run");
    }
    run.series = read_csv_table(ts);
    (void)run.series.column("t_s");
    (void)run.series.column("V");
    run.trajectory = read_csv_table(dir / "trajectory.csv");
    if (fs::exists(dir / "events.csv")) {
      // t_s,kind,detail: the jumps' times.
      std::ifstream in(dir / "events.csv");
      std::string line;
      std::getline(in, line);
      for (std::size_t line_no = 2; std::getline(in, line); ++line_no) {
        const std::size_t c1 = line.find(',');
        if (c1 == std::string::npos) continue;
        const std::size_t c2 = line.find(',', c1 + 1);
        if (line.substr(c1 + 1, c2 - c1 - 1) != "jump") continue;
        const double t = to_number(line.substr(0, c1));
        if (std::isnan(t)) {
          throw PictureInputError((dir / "events.csv").string() + ":" + std::to_string(line_no) + ": the time '" +
                                  line.substr(0, std::min<std::size_t>(c1, 40)) + "' of a jump is not a finite number");
        }
        run.jump_times_s.push_back(t);
      }
    }
    run.label = engine::controller_label(run.log);
    ++controller_count[run.label];
    runs.push_back(std::move(run));
  }
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (controller_count[runs[i].label] > 1) {
      runs[i].label += " (" + fs::path(dirs[i]).lexically_normal().filename().string() + ")";
      if (runs[i].label.ends_with(" ()")) runs[i].label = dirs[i].string();
    }
  }
  return runs;
}

std::vector<std::pair<std::string, r::LinePlot>> run_plots(const std::vector<RunSeries>& runs) {
  std::vector<std::pair<std::string, r::LinePlot>> plots;
  if (runs.empty()) return plots;
  const bool single = runs.size() == 1;
  const std::string t_label = "time t (s)";

  {  // V(t), log axis, jumps, tolerance.
    r::LinePlot p;
    p.axes.title = title_of(runs, "V(t)");
    p.axes.x_label = t_label;
    p.axes.y_label = "V = |p|\u00b2 (log scale)";
    p.axes.y_scale = r::AxisScale::Log10;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      p.series.push_back(
          line(single ? "V" : runs[k].label, runs[k].series.column("t_s"), runs[k].series.column("V"), k));
    }
    if (single) {
      for (double t : runs.front().jump_times_s) {
        p.references.push_back({"jump of k", true, t, r::Color::rgb8(200, 60, 60).with_alpha(0.45F), 1.0, 4.0, 3.0});
      }
    }
    p.references.push_back({"metrics.convergence_v_tolerance", false,
                            runs.front().log.scenario.metrics.convergence_v_tolerance, r::Color::rgb8(90, 90, 90), 1.5,
                            8.0, 4.0});
    plots.emplace_back("V.png", std::move(p));
  }

  {  // The verdict in metres: the farthest robot's first-order distance to its targets, the tolerance.
    r::LinePlot p;
    p.axes.title = title_of(runs, "distance to the target set");
    p.axes.x_label = t_label;
    p.axes.y_label = "farthest robot's |p_r| / |grad p_r| (m, log scale)";
    p.axes.y_scale = r::AxisScale::Log10;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      if (!runs[k].series.has("target_distance_m")) continue;
      p.series.push_back(line(single ? "farthest robot" : runs[k].label, runs[k].series.column("t_s"),
                              runs[k].series.column("target_distance_m"), k));
    }
    if (!p.series.empty()) {
      const double tol = runs.front().log.scenario.timing.convergence_tolerance_m;
      p.references.push_back({"convergence tolerance " + r::format_tick(tol, tol / 100.0) + " m", false, tol,
                              r::Color::rgb8(90, 90, 90), 1.5, 8.0, 4.0});
      plots.emplace_back("target_distance.png", std::move(p));
    }
  }

  {  // Distances with thresholds: one plot for a single run; pair distances and clearances apart for several.
    r::LinePlot p, q;
    p.axes.title = title_of(runs, single ? "least pair distance and obstacle clearance" : "least pair distance");
    q.axes.title = title_of(runs, "least obstacle clearance");
    for (r::LinePlot* plot : {&p, &q}) {
      plot->axes.x_label = t_label;
      plot->axes.y_label = "distance (m)";
    }
    r::LinePlot& clearance_plot = single ? p : q;
    std::size_t colour = 0;
    double least_sum = std::numeric_limits<double>::infinity();
    bool any = false, clearance = false;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const RunSeries& run = runs[k];
      if (run.series.has("min_pair_distance_m")) {
        any = true;
        p.series.push_back(line(single ? "least pair distance |P_i - P_j|" : run.label, run.series.column("t_s"),
                                run.series.column("min_pair_distance_m"), single ? colour++ : k));
        const auto& robots = run.log.scenario.robots;
        for (std::size_t i = 0; i < robots.size(); ++i) {
          for (std::size_t j = i + 1; j < robots.size(); ++j) {
            least_sum = std::min(least_sum, robots[i].collision_radius_m + robots[j].collision_radius_m);
          }
        }
      }
      if (run.series.has("min_obstacle_clearance_m")) {
        clearance = true;
        r::PlotSeries s = line(single ? "least obstacle clearance" : run.label, run.series.column("t_s"),
                               run.series.column("min_obstacle_clearance_m"), single ? colour++ : k);
        if (single) {
          s.dash_px = 8.0;
          s.gap_px = 4.0;
        }
        clearance_plot.series.push_back(std::move(s));
      }
    }
    // Thresholds: in the colour of the distance they bound for one run, dark grey for several.
    const r::Color grey = r::Color::rgb8(70, 70, 70);
    if (any && std::isfinite(least_sum)) {
      p.references.push_back({"pair collision: r_i + r_j = " + r::format_tick(least_sum, least_sum / 100.0) + " m",
                              false, least_sum, single ? r::robot_color(0) : grey, 1.2, 3.0, 3.0});
    }
    if (clearance) {
      clearance_plot.references.push_back(
          {"obstacle boundary (clearance 0)", false, 0.0, single ? r::robot_color(1) : grey, 1.2, 3.0, 3.0});
    }
    if (any || (single && clearance)) plots.emplace_back("distances.png", std::move(p));
    if (!single && clearance) plots.emplace_back("clearance.png", std::move(q));
  }

  {  // gamma1, gamma2 on a log axis; chi linear.
    r::LinePlot g, c;
    g.axes.title = title_of(runs, "gains gamma1, gamma2");
    g.axes.x_label = t_label;
    g.axes.y_label = "gain";
    g.axes.y_scale = r::AxisScale::Log10;
    c.axes.title = title_of(runs, "patrol speeds chi");
    c.axes.x_label = t_label;
    c.axes.y_label = "chi";
    std::size_t colour = 0, chi_colour = 0;
    for (const RunSeries& run : runs) {
      if (!run.series.has("gamma1")) continue;
      const std::string pre = single ? "" : run.label + ": ";
      g.series.push_back(line(pre + "gamma1", run.series.column("t_s"), run.series.column("gamma1"), colour++));
      r::PlotSeries g2 = line(pre + "gamma2", run.series.column("t_s"), run.series.column("gamma2"), colour++);
      g2.dash_px = 8.0;
      g2.gap_px = 4.0;
      g.series.push_back(std::move(g2));
      for (std::size_t j = 1; run.series.has("chi_" + std::to_string(j)); ++j) {
        c.series.push_back(line(pre + "chi_" + std::to_string(j), run.series.column("t_s"),
                                run.series.column("chi_" + std::to_string(j)), chi_colour++));
      }
    }
    if (single) {
      for (double t : runs.front().jump_times_s) {
        g.references.push_back({"jump of k", true, t, r::Color::rgb8(200, 60, 60).with_alpha(0.45F), 1.0, 4.0, 3.0});
        c.references.push_back({"jump of k", true, t, r::Color::rgb8(200, 60, 60).with_alpha(0.45F), 1.0, 4.0, 3.0});
      }
    }
    if (!g.series.empty()) plots.emplace_back("gains.png", std::move(g));
    if (!c.series.empty()) plots.emplace_back("chi.png", std::move(c));
  }

  {  // Wheel speeds and the limit.
    r::LinePlot p;
    p.axes.title = title_of(runs, single ? "wheel speeds (faster wheel of each robot)" : "fastest wheel of all robots");
    p.axes.x_label = t_label;
    p.axes.y_label = "|wheel speed| (rad/s)";
    double limit = 0.0;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      std::vector<double> times;
      const auto speeds = wheel_speeds(runs[k], times);
      for (const auto& robot : runs[k].log.scenario.robots) limit = std::max(limit, robot.body.wheel_speed_max_radps);
      if (single && speeds.size() <= 8) {
        for (std::size_t i = 0; i < speeds.size(); ++i)
          p.series.push_back(line("robot " + std::to_string(i + 1), times, speeds[i], i));
      } else {
        std::vector<double> fastest(times.size(), 0.0);
        for (const auto& s : speeds) {
          for (std::size_t j = 0; j < times.size(); ++j) fastest[j] = std::max(fastest[j], s[j]);
        }
        p.series.push_back(line(single ? "fastest wheel" : runs[k].label, times, fastest, k));
      }
    }
    if (limit > 0.0) {
      p.references.push_back({"wheel speed limit", false, limit, r::Color::rgb8(200, 60, 60), 1.5, 8.0, 4.0});
      // Head room above the limit for the legend.
      double top = 1.35 * limit;
      for (const auto& s : p.series) {
        for (double y : s.y) top = std::isfinite(y) ? std::max(top, 1.05 * y) : top;
      }
      p.axes.y_range = r::AxisRange{-0.03 * top, top};
    }
    plots.emplace_back("wheels.png", std::move(p));
  }

  const auto simple = [&](const std::string& file, const std::string& what, const std::string& y_label,
                          const std::vector<std::pair<std::string, std::string>>& columns) {
    r::LinePlot p;
    p.axes.title = title_of(runs, what);
    p.axes.x_label = t_label;
    p.axes.y_label = y_label;
    std::size_t colour = 0;
    for (const RunSeries& run : runs) {
      for (const auto& [column, name] : columns) {
        if (!run.series.has(column)) continue;
        p.series.push_back(line(single ? name : run.label + ": " + name, run.series.column("t_s"),
                                run.series.column(column), colour++));
      }
    }
    if (p.series.empty()) return;
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
    for (const auto& series : p.series) {
      for (double y : series.y) {
        if (std::isfinite(y) && y > 0.0) {
          lo = std::min(lo, y);
          hi = std::max(hi, y);
        }
      }
    }
    if (file == "saturation.png") {
      // A fraction: from 0 to the largest value (at least 1 %, at most 1).
      const double top = std::clamp(hi, 0.01, 1.0);
      p.axes.y_range = r::AxisRange{-0.05 * top, 1.05 * top};
    } else if (file == "slip.png" && hi > 0.0 && hi / lo >= 100.0) {
      p.axes.y_scale = r::AxisScale::Log10;  // slip spans decades (start-up transients, then creep)
    }
    plots.emplace_back(file, std::move(p));
  };
  simple("saturation.png", "wheel saturation", "clipped wheel commands (fraction)",
         {{"saturation_fraction", "saturated wheels"}});
  simple("slip.png", "wheel slip", "|rim speed - ground speed| (m/s)",
         {{"slip_mean_mps", "mean slip"}, {"slip_max_mps", "max slip"}});
  {  // The baselines' safety filter: active constraints (solid) and, for the QP, its iterations (dashed), per run.
    r::LinePlot p;
    p.axes.title = title_of(runs, "safety filter");
    p.axes.x_label = t_label;
    p.axes.y_label = "count per tick";
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const RunSeries& run = runs[k];
      if (!run.series.has("active_constraints")) continue;
      const std::string pre = single ? "" : run.label + ": ";
      const bool orca = run.log.scenario.controller.type == controller::ControllerType::Orca;
      p.series.push_back(line(pre + (orca ? "robots bound by their LP" : "active constraints"),
                              run.series.column("t_s"), run.series.column("active_constraints"), k));
      if (!orca) {
        r::PlotSeries it =
            line(pre + "QP iterations", run.series.column("t_s"), run.series.column("solver_iterations"), k);
        it.dash_px = 6.0;
        it.gap_px = 4.0;
        it.line_width_px = 1.5;
        p.series.push_back(std::move(it));
      }
    }
    if (!p.series.empty()) plots.emplace_back("safety.png", std::move(p));
  }
  return plots;
}

std::vector<fs::path> write_run_plots(const std::vector<RunSeries>& runs, const fs::path& out_dir, r::ImageSize size) {
  const fs::path dir = out_dir / "plots";
  prepare_output_folder(dir);
  r::PlotRenderer renderer(size);
  std::vector<fs::path> written;
  for (const auto& [file, plot] : run_plots(runs)) {
    // run --force removes exactly these names again (engine::remove_run_outputs).
    if (!engine::is_run_plot_file(file))
      throw std::logic_error("plot file " + file + " is not in engine::kRunPlotFiles");
    const fs::path path = dir / file;
    r::write_png(path.string(), renderer.render(plot));
    written.push_back(path);
  }
  return written;
}

}  // namespace hybridnav::pictures
