#include "engine/campaigns/campaign_statistics.hpp"

#include "common/number_text.hpp"
#include "common/sample_quantile.hpp"
#include "common/text_file.hpp"
#include "engine/campaigns/campaign_runner.hpp"
#include "engine/run_output.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <system_error>

namespace hybridnav::engine {

namespace fs = std::filesystem;

namespace {

std::optional<double> finite_value(const std::optional<double>& v) { return v && std::isfinite(*v) ? v : std::nullopt; }

// The patrol rate of a run: |laps per minute| of each P, averaged over the robots (none: no laps).
std::optional<double> patrol_rate_lpm(const RunSummary& j) {
  if (j.laps_per_minute.empty()) return std::nullopt;
  double sum = 0.0;
  for (double l : j.laps_per_minute) sum += std::abs(l);
  return sum / static_cast<double>(j.laps_per_minute.size());
}

std::optional<double> parse_number(const std::string& s) {
  double v = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::vector<std::size_t> varying_axes(const CampaignPlan& plan) {
  std::vector<std::size_t> out;
  for (std::size_t a = 0; a < plan.spec.axes.size(); ++a) {
    if (plan.spec.axes[a].values.size() > 1) out.push_back(a);
  }
  return out;
}

}  // namespace

Quantiles quantiles(std::vector<double> values) {
  values = common::sorted_finite(std::move(values));
  Quantiles q;
  q.n = values.size();
  if (values.empty()) return q;
  q.min = values.front();
  q.p10 = common::quantile_sorted(values, 0.1);
  q.median = common::quantile_sorted(values, 0.5);
  q.p90 = common::quantile_sorted(values, 0.9);
  q.max = values.back();
  return q;
}

std::vector<CellStatistics> cell_statistics(const CampaignData& data) {
  const auto& plan = data.plan;
  std::vector<CellStatistics> out(plan.cell_count);
  std::vector<std::vector<double>> dist(plan.cell_count), ttc(plan.cell_count), sat(plan.cell_count),
      speed(plan.cell_count), target(plan.cell_count), final_v(plan.cell_count), laps(plan.cell_count);
  std::vector<std::map<std::string, std::size_t>> reasons(plan.cell_count);
  for (std::size_t c = 0; c < plan.cell_count; ++c) {
    out[c].cell = c;
    out[c].values = plan.cell_values(c);
  }
  for (const auto& rec : data.runs) {
    CellStatistics& s = out[rec.run.cell];
    const RunSummary& j = rec.summary;
    ++s.runs;
    if (run_succeeded(j)) ++s.successes;
    if (!j.ok()) {
      ++s.failed;
      ++reasons[rec.run.cell][j.error.value_or("(no reason given)")];
    }
    if (j.ok() && j.converged) ++s.converged;  // failed runs never converge (older summaries may say so)
    if (j.convergence_v_tolerance && !j.convergence_tolerance_m) ++s.v_verdict_runs;
    if (j.collisions && *j.collisions > 0) {
      ++s.runs_with_collisions;
      s.collisions += static_cast<std::size_t>(*j.collisions);
    }
    if (j.physics && (j.physics->contacts_robot_robot > 0 || j.physics->contacts_robot_obstacle > 0)) {
      ++s.runs_with_contacts;
    }
    if (j.ok()) {
      if (const auto d = finite_value(j.min_pair_distance_m)) dist[rec.run.cell].push_back(*d);
      if (const auto t = finite_value(j.time_to_converge_s)) ttc[rec.run.cell].push_back(*t);
      if (j.physics) sat[rec.run.cell].push_back(j.physics->saturation_fraction);
      if (const auto v = finite_value(j.mean_speed_mps)) speed[rec.run.cell].push_back(*v);
      if (const auto d = finite_value(j.final_target_distance_m)) target[rec.run.cell].push_back(*d);
      if (const auto v = finite_value(j.final_V)) final_v[rec.run.cell].push_back(*v);
      if (const auto l = patrol_rate_lpm(j)) laps[rec.run.cell].push_back(*l);
    }
  }
  constexpr double z = 1.959963984540054;
  for (std::size_t c = 0; c < plan.cell_count; ++c) {
    CellStatistics& s = out[c];
    if (s.runs > 0) {
      const double n = static_cast<double>(s.runs);
      const double p = static_cast<double>(s.successes) / n;
      s.success_rate = p;
      const double denom = 1.0 + z * z / n;
      const double centre = (p + z * z / (2 * n)) / denom;
      const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom;
      s.wilson_low = std::max(0.0, centre - half);
      s.wilson_high = std::min(1.0, centre + half);
    }
    s.min_pair_distance_m = quantiles(dist[c]);
    s.time_to_converge_s = quantiles(ttc[c]);
    s.final_target_distance_m = quantiles(target[c]);
    s.saturation_fraction = quantiles(sat[c]);
    s.mean_speed_mps = quantiles(speed[c]);
    s.final_V = quantiles(final_v[c]);
    s.patrol_rate_lpm = quantiles(laps[c]);
    for (const auto& [reason, count] : reasons[c]) s.failure_reasons.emplace_back(reason, count);
    std::stable_sort(s.failure_reasons.begin(), s.failure_reasons.end(),
                     [](const auto& a, const auto& b) { return a.second > b.second; });
  }
  return out;
}

int success_plot_axis(const CampaignPlan& plan, const std::string& x_key) {
  const auto& axes = plan.spec.axes;
  if (!x_key.empty()) {
    for (std::size_t a = 0; a < axes.size(); ++a) {
      if (axes[a].key == x_key) return static_cast<int>(a);
    }
    std::string keys;
    for (const auto& a : axes) keys += (keys.empty() ? "" : ", ") + a.key;
    throw std::invalid_argument("--plot-x " + x_key + " is not a swept key (swept: " + (keys.empty() ? "none" : keys) +
                                ")");
  }
  for (std::size_t a = 0; a < axes.size(); ++a) {
    if (axes[a].values.size() > 1 && axes[a].key.starts_with("noise.")) return static_cast<int>(a);
  }
  for (std::size_t a = 0; a < axes.size(); ++a) {
    if (axes[a].values.size() > 1) return static_cast<int>(a);
  }
  return -1;
}

SuccessPlotData success_plot_data(const CampaignData& data, const std::vector<CellStatistics>& stats, int axis) {
  const auto& plan = data.plan;
  SuccessPlotData out;
  if (axis < 0) {
    out.x_label = "cell";
    SuccessSeries s;
    for (const auto& c : stats) {
      s.x.push_back(static_cast<double>(c.cell));
      s.rate.push_back(c.success_rate);
      s.low.push_back(c.wilson_low);
      s.high.push_back(c.wilson_high);
    }
    out.series.push_back(std::move(s));
    return out;
  }
  const auto& ax = plan.spec.axes[static_cast<std::size_t>(axis)];
  out.x_label = ax.key;
  out.x_value_labels = ax.values;
  std::vector<double> xs;
  for (std::size_t v = 0; v < ax.values.size(); ++v) {
    const auto n = parse_number(ax.values[v]);
    if (!n) out.numeric_x = false;
    xs.push_back(n.value_or(0.0));
  }
  if (!out.numeric_x) {
    for (std::size_t v = 0; v < xs.size(); ++v) xs[v] = static_cast<double>(v + 1);
  }
  std::vector<std::size_t> others;
  for (std::size_t a : varying_axes(plan)) {
    if (static_cast<int>(a) != axis) others.push_back(a);
  }
  std::map<std::string, std::size_t> series_of;
  for (const auto& c : stats) {
    const auto coords = plan.cell_coordinates(c.cell);
    std::string name;
    for (std::size_t a : others) {
      name += (name.empty() ? "" : ", ") + plan.spec.axes[a].key + "=" + plan.spec.axes[a].values[coords[a]];
    }
    auto it = series_of.find(name);
    if (it == series_of.end()) {
      it = series_of.emplace(name, out.series.size()).first;
      out.series.push_back({name, {}, {}, {}, {}});
    }
    auto& s = out.series[it->second];
    s.x.push_back(xs[coords[static_cast<std::size_t>(axis)]]);
    s.rate.push_back(c.success_rate);
    s.low.push_back(c.wilson_low);
    s.high.push_back(c.wilson_high);
  }
  for (auto& s : out.series) {
    std::vector<std::size_t> order(s.x.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.x[a] < s.x[b]; });
    SuccessSeries sorted{s.name, {}, {}, {}, {}};
    for (std::size_t i : order) {
      sorted.x.push_back(s.x[i]);
      sorted.rate.push_back(s.rate[i]);
      sorted.low.push_back(s.low[i]);
      sorted.high.push_back(s.high[i]);
    }
    s = std::move(sorted);
  }
  return out;
}

std::vector<CellSample> min_distance_samples(const CampaignData& data) {
  const auto& plan = data.plan;
  const auto varying = varying_axes(plan);
  std::vector<CellSample> out(plan.cell_count);
  for (std::size_t c = 0; c < plan.cell_count; ++c) {
    const auto values = plan.cell_values(c);
    std::string label;
    if (varying.empty()) {
      label = "all runs";
    } else if (plan.cell_count <= 8) {
      for (std::size_t a : varying) label += (label.empty() ? "" : ", ") + values[a];
    } else {
      label = std::to_string(c);
    }
    out[c].label = label;
  }
  for (const auto& rec : data.runs) {
    if (!rec.summary.ok()) continue;
    if (const auto d = finite_value(rec.summary.min_pair_distance_m)) out[rec.run.cell].values.push_back(*d);
  }
  return out;
}

std::optional<ControllerComparison> controller_comparison(const CampaignData& data) {
  const auto& plan = data.plan;
  const auto& axes = plan.spec.axes;
  std::optional<std::size_t> axis;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    if (axes[a].key == "controller.type" && axes[a].values.size() > 1) axis = a;
  }
  if (!axis) return std::nullopt;
  ControllerComparison cmp;
  cmp.axis = *axis;
  cmp.controllers = axes[*axis].values;
  for (std::size_t a : varying_axes(plan)) {
    if (a != *axis) cmp.other_axes.push_back(a);
  }
  // Rows in the order their first cell appears; a cell's row from its other coordinates.
  std::map<std::vector<std::size_t>, std::size_t> row_of;
  std::vector<std::size_t> cell_row(plan.cell_count);
  for (std::size_t c = 0; c < plan.cell_count; ++c) {
    const auto coords = plan.cell_coordinates(c);
    std::vector<std::size_t> key;
    for (std::size_t a : cmp.other_axes) key.push_back(coords[a]);
    auto it = row_of.find(key);
    if (it == row_of.end()) {
      it = row_of.emplace(key, cmp.rows.size()).first;
      ControllerComparisonRow row;
      for (std::size_t a : cmp.other_axes) {
        row.values.push_back(axes[a].values[coords[a]]);
        row.label += (row.label.empty() ? "" : ", ") + axes[a].key + "=" + axes[a].values[coords[a]];
      }
      if (row.label.empty()) row.label = "all runs";
      row.groups.resize(cmp.controllers.size());
      cmp.rows.push_back(std::move(row));
    }
    cell_row[c] = it->second;
  }
  struct Samples {
    std::vector<double> dist, ttc, sat, speed, laps;
  };
  std::vector<std::vector<Samples>> samples(cmp.rows.size(), std::vector<Samples>(cmp.controllers.size()));
  for (const auto& rec : data.runs) {
    const std::size_t r = cell_row[rec.run.cell];
    const std::size_t k = plan.cell_coordinates(rec.run.cell)[*axis];
    ControllerGroup& g = cmp.rows[r].groups[k];
    Samples& x = samples[r][k];
    const RunSummary& j = rec.summary;
    ++g.runs;
    if (run_succeeded(j)) ++g.successes;
    if (j.physics && (j.physics->contacts_robot_robot > 0 || j.physics->contacts_robot_obstacle > 0))
      ++g.runs_with_contacts;
    if (j.collisions && *j.collisions > 0) ++g.runs_with_collisions;
    if (!j.ok()) continue;
    if (const auto d = finite_value(j.min_pair_distance_m)) x.dist.push_back(*d);
    if (const auto t = finite_value(j.time_to_converge_s)) x.ttc.push_back(*t);
    if (j.physics) x.sat.push_back(j.physics->saturation_fraction);
    if (const auto v = finite_value(j.mean_speed_mps)) x.speed.push_back(*v);
    if (const auto l = patrol_rate_lpm(j)) x.laps.push_back(*l);
  }
  for (std::size_t r = 0; r < cmp.rows.size(); ++r) {
    for (std::size_t k = 0; k < cmp.controllers.size(); ++k) {
      ControllerGroup& g = cmp.rows[r].groups[k];
      g.min_pair_distance_m = quantiles(samples[r][k].dist);
      g.time_to_converge_s = quantiles(samples[r][k].ttc);
      g.saturation_fraction = quantiles(samples[r][k].sat);
      g.mean_speed_mps = quantiles(samples[r][k].speed);
      g.patrol_rate_lpm = quantiles(samples[r][k].laps);
    }
  }
  return cmp;
}

std::vector<ControllerPlotData> controller_plot_data(const CampaignData& data, const ControllerComparison& cmp) {
  const auto& axes = data.plan.spec.axes;
  // x: the other axis's values when there is exactly one, else the row number.
  std::vector<double> xs;
  std::string x_label;
  std::vector<std::string> x_value_labels;
  bool numeric = true;
  if (cmp.other_axes.size() == 1) {
    x_label = axes[cmp.other_axes.front()].key;
    for (const auto& row : cmp.rows) {
      const auto n = parse_number(row.values.front());
      if (!n) numeric = false;
      xs.push_back(n.value_or(0.0));
      x_value_labels.push_back(row.values.front());
    }
  } else {
    x_label = cmp.other_axes.empty() ? "all runs" : "row of the side-by-side table in report.md";
    numeric = false;
    for (const auto& row : cmp.rows) x_value_labels.push_back(row.label);
  }
  if (!numeric) {
    xs.clear();
    for (std::size_t r = 0; r < cmp.rows.size(); ++r) xs.push_back(static_cast<double>(r + 1));
  }
  std::vector<std::size_t> order(cmp.rows.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return xs[a] < xs[b]; });
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto median = [nan](const Quantiles& q) { return q.n == 0 ? nan : q.median; };
  std::vector<ControllerPlotData> out;
  auto add = [&](const std::string& metric, const std::string& file, bool fraction, const auto& value) {
    ControllerPlotData d;
    d.metric = metric;
    d.file = file;
    d.fraction = fraction;
    d.x_label = x_label;
    d.numeric_x = numeric;
    d.x_value_labels = x_value_labels;
    for (std::size_t k = 0; k < cmp.controllers.size(); ++k) {
      ControllerPlotData::Series s{cmp.controllers[k], {}, {}};
      for (std::size_t r : order) {
        s.x.push_back(xs[r]);
        s.y.push_back(value(cmp.rows[r].groups[k]));
      }
      d.series.push_back(std::move(s));
    }
    out.push_back(std::move(d));
  };
  add("success rate", "controllers_success_rate.png", true, [nan](const ControllerGroup& g) {
    return g.runs ? static_cast<double>(g.successes) / static_cast<double>(g.runs) : nan;
  });
  add("min_pair_distance_m, median (m)", "controllers_min_pair_distance.png", false,
      [&](const ControllerGroup& g) { return median(g.min_pair_distance_m); });
  add("time_to_converge_s, median (s)", "controllers_time_to_converge.png", false,
      [&](const ControllerGroup& g) { return median(g.time_to_converge_s); });
  if (data.plan.spec.mode == RunMode::Physics) {
    add("saturation_fraction, median", "controllers_saturation_fraction.png", true,
        [&](const ControllerGroup& g) { return median(g.saturation_fraction); });
  }
  add("mean_speed_mps, median (m/s)", "controllers_mean_speed.png", false,
      [&](const ControllerGroup& g) { return median(g.mean_speed_mps); });
  add("patrol rate, median (laps/min)", "controllers_patrol_rate.png", false,
      [&](const ControllerGroup& g) { return median(g.patrol_rate_lpm); });
  return out;
}

}  // namespace hybridnav::engine
