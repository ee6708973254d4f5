#include "view/view_data.hpp"

#include "common/csv_text.hpp"
#include "engine/campaigns/campaign_merge.hpp"
#include "engine/campaigns/campaign_runner.hpp"
#include "engine/run_folder_contents.hpp"
#include "engine/run_summary.hpp"
#include "pictures/run_plots.hpp"
#include "render/palette.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hybridnav::view {

namespace fs = std::filesystem;
namespace r = hybridnav::render;
using nlohmann::json;

void append_short_json(std::string& out, double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 6);
  if (!std::isfinite(v) || ec != std::errc{}) {
    out += "null";
    return;
  }
  out.append(buf, static_cast<std::size_t>(end - buf));
}

void append_fixed_json(std::string& out, double v, int decimals) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  if (!std::isfinite(v) || ec != std::errc{}) return append_short_json(out, v);
  char* last = end;
  if (std::find(buf, last, '.') != last) {
    while (last[-1] == '0') --last;
    if (last[-1] == '.') --last;
  }
  if (last - buf == 2 && buf[0] == '-' && buf[1] == '0') {
    out += '0';
    return;
  }
  out.append(buf, static_cast<std::size_t>(last - buf));
}

std::string fixed_json(double v, int decimals) {
  std::string out;
  append_fixed_json(out, v, decimals);
  return out;
}

std::string short_json(double v) {
  std::string out;
  append_short_json(out, v);
  return out;
}

std::string base64(std::string_view bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += table[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string float_array_json(const std::vector<double>& values, bool single_precision) {
  static_assert(std::endian::native == std::endian::little, "the page reads little-endian floats");
  std::string bytes;
  if (single_precision) {
    bytes.resize(values.size() * sizeof(float));
    for (std::size_t i = 0; i < values.size(); ++i) {
      const float f = static_cast<float>(values[i]);
      std::memcpy(bytes.data() + i * sizeof(float), &f, sizeof f);
    }
  } else {
    bytes.resize(values.size() * sizeof(double));
    if (!values.empty()) std::memcpy(bytes.data(), values.data(), bytes.size());
  }
  return std::string(single_precision ? "{\"f32\":\"" : "{\"f64\":\"") + base64(bytes) + "\"}";
}

namespace {

std::string hex(r::Color c) {
  static const char* digits = "0123456789abcdef";
  std::string s = "#";
  for (float v : {c.r, c.g, c.b, c.a}) {
    const unsigned b = r::to_byte(v);
    s += digits[b >> 4];
    s += digits[b & 15];
  }
  return s;
}

void append_array(std::string& out, const std::vector<double>& values, int decimals) {
  out += '[';
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) out += ',';
    out += decimals >= 0 ? fixed_json(values[i], decimals) : short_json(values[i]);
  }
  out += ']';
}

json points_json(const std::vector<r::Vec2>& points) {
  // Flat [x0, y0, x1, y1, ...] (m), as raw numbers rounded to 1e-5 m.
  std::string text;
  std::vector<double> flat;
  flat.reserve(points.size() * 2);
  for (const auto& p : points) {
    flat.push_back(p.x);
    flat.push_back(p.y);
  }
  append_array(text, flat, kPositionDecimals);
  return json::parse(text);
}

const char* shape_name(r::ObstacleBody::Shape s) {
  switch (s) {
    case r::ObstacleBody::Shape::Box:
      return "box";
    case r::ObstacleBody::Shape::Disc:
      return "disc";
    case r::ObstacleBody::Shape::Ellipse:
      return "ellipse";
    case r::ObstacleBody::Shape::Polygon:
      return "polygon";
  }
  return "box";
}

const char* goal_style(r::GoalMarker::Style s) {
  switch (s) {
    case r::GoalMarker::Style::Cross:
      return "cross";
    case r::GoalMarker::Style::Target:
      return "target";
    case r::GoalMarker::Style::Dot:
      return "dot";
  }
  return "cross";
}

// events.csv as [[t_s, kind, detail], ...]; an absent file gives [].
json events_json(const fs::path& path) {
  json events = json::array();
  std::ifstream in(path);
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (header) {
      header = false;
      continue;
    }
    auto f = common::csv_fields(line);
    if (f.size() < 2) continue;
    double t = 0.0;
    std::from_chars(f[0].data(), f[0].data() + f[0].size(), t);
    events.push_back({t, f[1], f.size() > 2 ? f[2] : std::string()});
  }
  return events;
}

// The run plots as the page's charts: every series refers to one of the shared x arrays.
std::string plots_json(const std::vector<std::pair<std::string, r::LinePlot>>& plots) {
  std::vector<const std::vector<double>*> xs;
  const auto x_index = [&xs](const std::vector<double>& x) {
    for (std::size_t i = 0; i < xs.size(); ++i) {
      if (*xs[i] == x) return i;
    }
    xs.push_back(&x);
    return xs.size() - 1;
  };
  std::string body = "[";
  for (std::size_t p = 0; p < plots.size(); ++p) {
    const auto& [file, plot] = plots[p];
    json head;
    head["id"] = file.substr(0, file.rfind('.'));
    head["title"] = plot.axes.title;
    head["x_label"] = plot.axes.x_label;
    head["y_label"] = plot.axes.y_label;
    head["y_log"] = plot.axes.y_scale == r::AxisScale::Log10;
    if (plot.axes.y_range) head["y_range"] = {plot.axes.y_range->min, plot.axes.y_range->max};
    json refs = json::array();
    for (const auto& ref : plot.references) {
      refs.push_back({{"name", ref.name},
                      {"vertical", ref.vertical},
                      {"value", ref.value},
                      {"color", hex(ref.color)},
                      {"dash", ref.dash_px > 0.0}});
    }
    head["refs"] = refs;
    std::string text = head.dump();
    text.pop_back();
    text += ",\"series\":[";
    for (std::size_t s = 0; s < plot.series.size(); ++s) {
      const auto& series = plot.series[s];
      if (s) text += ',';
      json meta{{"name", series.name},
                {"color", hex(series.color.value_or(r::robot_color(s)))},
                {"dash", series.dash_px > 0.0},
                {"x", x_index(series.x)}};
      std::string m = meta.dump();
      m.pop_back();
      // Single precision, except on log axes (values there may lie below float's range).
      text += m + ",\"y\":" + float_array_json(series.y, plot.axes.y_scale != r::AxisScale::Log10);
      text += '}';
    }
    text += "]}";
    if (p) body += ',';
    body += text;
  }
  body += "]";
  std::string out = "{\"xs\":[";
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (i) out += ',';
    out += float_array_json(*xs[i], false);
  }
  out += "],\"plots\":" + body + "}";
  return out;
}

std::string run_json(const pictures::RunSeries& run, const std::string& label) {
  const engine::RunFolderContents& log = run.log;
  const pictures::RunPictures pictures(log);
  json head;
  head["label"] = label;
  head["dir"] = log.dir.string();
  head["scenario"] = log.scenario.name;
  head["controller"] = engine::controller_label(log);
  head["scene"] = scene_json(pictures);
  head["events"] = events_json(log.dir / "events.csv");
  head["jumps"] = run.jump_times_s;
  try {
    head["summary"] = engine::to_json(engine::read_run_summary(log.dir / "summary.json"));
  } catch (const std::exception&) {
    head["summary"] = nullptr;
  }
  head["notes"] = log.notes;
  std::string out = head.dump();
  out.pop_back();

  // The trajectory, sample-major ([k * n + i] is robot i at times[k]).
  const std::size_t n = log.robot_count;
  out += ",\"traj\":{\"n\":" + std::to_string(n) + ",\"t\":" + float_array_json(log.times_s, false);
  std::vector<double> x, y, th, ax, ay;
  for (const auto& s : log.samples) {
    x.push_back(s.x_m);
    y.push_back(s.y_m);
    th.push_back(s.theta_rad);
    if (log.logged_axle) {
      ax.push_back(s.axle_x_m);
      ay.push_back(s.axle_y_m);
    }
  }
  out += ",\"x\":" + float_array_json(x, true);
  out += ",\"y\":" + float_array_json(y, true);
  out += ",\"th\":" + float_array_json(th, true);
  if (log.logged_axle) {
    out += ",\"ax\":" + float_array_json(ax, true);
    out += ",\"ay\":" + float_array_json(ay, true);
  }
  // Speeds and wheel speeds, when trajectory.csv has them and its rows match the samples.
  const pictures::CsvTable& t = run.trajectory;
  const std::pair<const char*, const char*> extra[] = {
      {"v", "v_mps"}, {"w", "omega_radps"}, {"wl", "wheel_left_radps"}, {"wr", "wheel_right_radps"}};
  for (const auto& [key, column] : extra) {
    if (!t.has(column) || t.rows() < log.samples.size()) continue;
    const auto c = static_cast<std::size_t>(std::find(t.columns.begin(), t.columns.end(), column) - t.columns.begin());
    const std::vector<double> values(t.values[c].begin(),
                                     t.values[c].begin() + static_cast<std::ptrdiff_t>(log.samples.size()));
    out += std::string(",\"") + key + "\":" + float_array_json(values, true);
  }
  out += "}";

  // The time series the cursor read-out shows (V, least pair distance, k).
  const pictures::CsvTable& ts = run.series;
  out += ",\"series\":{";
  bool first = true;
  for (std::size_t c = 0; c < ts.columns.size(); ++c) {
    const std::string& name = ts.columns[c];
    const bool wanted = name == "t_s" || name == "V" || name == "min_pair_distance_m" || name == "gamma1" ||
                        name == "gamma2" || name.starts_with("chi_") || name == "min_obstacle_clearance_m";
    if (!wanted) continue;
    if (!first) out += ',';
    first = false;
    out += json(name).dump() + ":" + float_array_json(ts.values[c], name != "t_s" && name != "V");
  }
  out += "},\"plots\":" + plots_json(pictures::run_plots({run})) + "}";
  return out;
}

}  // namespace

json scene_json(const pictures::RunPictures& pictures) {
  const engine::RunFolderContents& log = pictures.log();
  const r::Frame f = pictures.snapshot(log.start_s());
  json scene;
  scene["view"] = {f.view.x_min_m, f.view.x_max_m, f.view.y_min_m, f.view.y_max_m};
  json bodies = json::array();
  for (const auto& b : f.obstacles) {
    json o{{"shape", shape_name(b.shape)},
           {"cx", b.center_m.x},
           {"cy", b.center_m.y},
           {"yaw", b.yaw_rad},
           {"sx", b.size_x_m},
           {"sy", b.size_y_m},
           {"r", b.radius_m},
           {"rx", b.radius_x_m},
           {"ry", b.radius_y_m},
           {"fill", hex(b.fill)},
           {"outline", hex(b.outline)},
           {"outline_px", b.outline_width_px}};
    if (!b.polygon_m.empty()) o["polygon"] = points_json(b.polygon_m);
    bodies.push_back(o);
  }
  scene["bodies"] = bodies;
  json curves = json::array();
  for (const auto& c : f.curves) {
    curves.push_back({{"points", points_json(c.points_m)},
                      {"closed", c.closed},
                      {"color", hex(c.color)},
                      {"width_px", c.width_px},
                      {"dash_px", c.dash_px},
                      {"gap_px", c.gap_px}});
  }
  scene["curves"] = curves;
  json goals = json::array();
  for (const auto& g : f.goals) {
    const r::Color color = g.color ? *g.color : g.robot ? r::robot_color(*g.robot) : r::colors::black;
    goals.push_back({{"x", g.position_m.x},
                     {"y", g.position_m.y},
                     {"style", goal_style(g.style)},
                     {"size_px", g.size_px},
                     {"color", hex(color)}});
  }
  scene["goals"] = goals;
  json links = json::array();
  for (const auto& [a, b] : pictures.formation_pairs()) links.push_back({a, b});
  scene["links"] = links;
  json robots = json::array();
  for (std::size_t i = 0; i < f.robots.size(); ++i) {
    const r::RobotDrawing& d = f.robots[i];
    const worlds::ScenarioRobot& spec = log.scenario.robots[i];
    robots.push_back({{"name", d.label.value_or(std::to_string(i + 1))},
                      {"color", hex(d.accent_color.value_or(r::robot_color(i)))},
                      {"body", hex(d.body_color)},
                      {"body_r", d.body_radius_m},
                      {"wheel_r", d.wheel_radius_m},
                      {"wheel_w", d.wheel_width_m},
                      {"axle", d.axle_length_m},
                      {"lookahead", spec.lookahead_m},
                      {"collision_r", d.collision_radius_m.value_or(0.0)},
                      {"wheel_max", spec.body.wheel_speed_max_radps}});
  }
  scene["robots"] = robots;
  scene["trail_s"] = pictures.trail_s();
  scene["caption"] = pictures::controller_prefix(log);
  return scene;
}

json scenario_scene_json(const worlds::Scenario& scenario) {
  engine::RunFolderContents log;
  log.scenario = scenario;
  log.robot_count = scenario.robots.size();
  log.times_s = {0.0};
  for (const auto& robot : scenario.robots) {
    engine::RobotSample s;
    s.x_m = robot.initial.x_m;
    s.y_m = robot.initial.y_m;
    s.theta_rad = robot.initial.theta_rad;
    s.axle_x_m = robot.initial.x_m - robot.lookahead_m * std::cos(robot.initial.theta_rad);
    s.axle_y_m = robot.initial.y_m - robot.lookahead_m * std::sin(robot.initial.theta_rad);
    log.samples.push_back(s);
  }
  return scene_json(pictures::RunPictures(std::move(log)));
}

std::string run_json(const fs::path& run_dir, const std::string& label) {
  auto runs = pictures::read_run_series({run_dir});
  return run_json(runs.front(), label.empty() ? runs.front().label : label);
}

std::string runs_view_json(const std::vector<fs::path>& run_dirs, const std::vector<std::string>& files_prefix) {
  const auto runs = pictures::read_run_series(run_dirs);
  std::string out = "{\"kind\":\"runs\",\"runs\":[";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (i) out += ',';
    std::string text = run_json(runs[i], runs[i].label);
    text.pop_back();
    const std::string files = i < files_prefix.size() ? files_prefix[i] : "files/" + std::to_string(i) + "/";
    out += text + ",\"color\":" + json(hex(r::robot_color(i))).dump() + ",\"files\":" + json(files).dump() + "}";
  }
  out += "]";
  if (runs.size() > 1) out += ",\"overlay\":" + plots_json(pictures::run_plots(runs));
  out += "}";
  return out;
}

bool is_campaign_folder(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "plan.json", ec) && fs::is_directory(dir / "runs", ec);
}

std::string campaign_view_json(const fs::path& campaign_dir) {
  const engine::CampaignData data = engine::collect_campaign({campaign_dir});
  const auto stats = engine::cell_statistics(data);
  json c;
  c["name"] = data.plan.scenario_file;
  c["dir"] = campaign_dir.string();
  c["hash"] = data.plan.hash;
  c["runs_per_cell"] = data.plan.spec.runs_per_cell;
  json axes = json::array();
  for (const auto& a : data.plan.spec.axes) axes.push_back(a.key);
  c["axes"] = axes;
  json cells = json::array();
  for (const auto& s : stats) {
    cells.push_back(
        {{"cell", s.cell},
         {"values", s.values},
         {"runs", s.runs},
         {"successes", s.successes},
         {"success_rate", s.success_rate},
         {"wilson_low", s.wilson_low},
         {"wilson_high", s.wilson_high},
         {"failed", s.failed},
         {"converged", s.converged},
         {"collisions", s.collisions},
         {"min_pair_distance_median", s.min_pair_distance_m.n ? json(s.min_pair_distance_m.median) : json(nullptr)}});
  }
  c["cells"] = cells;
  json runs = json::array();
  for (const auto& rec : data.runs) {
    runs.push_back({{"index", rec.run.index},
                    {"cell", rec.run.cell},
                    {"replicate", rec.run.replicate},
                    {"seed", rec.run.seed},
                    {"status", engine::to_string(rec.summary.status)},
                    {"success", engine::run_succeeded(rec.summary)},
                    {"dir", fs::relative(rec.dir, campaign_dir).generic_string()}});
  }
  c["runs"] = runs;
  return json{{"kind", "campaign"}, {"campaign", c}}.dump();
}

std::string campaign_cell_json(const fs::path& campaign_dir, std::size_t cell) {
  const auto dirs = campaign_cell_runs(campaign_dir, cell);
  std::vector<std::string> prefixes;
  for (const auto& d : dirs) prefixes.push_back("files/0/" + fs::relative(d, campaign_dir).generic_string() + "/");
  return runs_view_json(dirs, prefixes);
}

std::vector<fs::path> campaign_cell_runs(const fs::path& campaign_dir, std::size_t cell) {
  const engine::CampaignData data = engine::collect_campaign({campaign_dir});
  if (cell >= data.plan.cell_count) throw std::out_of_range("the campaign has no cell " + std::to_string(cell));
  std::vector<fs::path> dirs;
  for (const auto& rec : data.runs) {
    if (rec.run.cell == cell) dirs.push_back(rec.dir);
  }
  return dirs;
}

}  // namespace hybridnav::view
