#include "engine/campaigns/campaign_report.hpp"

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

// Summary values as CSV cells: empty for null or absent, numbers in their shortest round-trip form.
std::string cell_of(double v) { return std::isfinite(v) ? common::run_file_number(v) : std::string(); }
std::string cell_of(const std::optional<double>& v) { return v ? cell_of(*v) : std::string(); }
std::string cell_of(std::uint64_t v) { return std::to_string(v); }
std::string cell_of(const std::optional<std::uint64_t>& v) { return v ? cell_of(*v) : std::string(); }
std::string cell_of(bool v) { return v ? "true" : "false"; }

template <auto Member>
std::string summary_cell(const RunSummary& s) {
  return cell_of(s.*Member);
}
template <auto Member>
std::string physics_cell(const RunSummary& s) {
  return s.physics ? cell_of((*s.physics).*Member) : std::string();
}

std::string num4(double v) { return common::significant_text(v, 4); }
std::string percent1(double fraction) { return common::fixed_text(100.0 * fraction, 1); }

std::string md_cell(std::string_view text, std::size_t max_chars = 240) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      if (i + 1 < text.size()) out += " / ";
    } else if (c == '|') {
      out += "\\|";
    } else if (c != '\r') {
      out.push_back(c);
    }
  }
  if (out.size() > max_chars) out = out.substr(0, max_chars) + "...";
  return out;
}

}  // namespace

const std::vector<SummaryColumn>& campaign_summary_columns() {
  static const std::vector<SummaryColumn> columns = {
      {"controller",
       [](const RunSummary& s) {
         return s.controller ? std::string(controller::to_string(*s.controller)) : std::string();
       }},
      {"sim_time_s", summary_cell<&RunSummary::sim_time_s>},
      {"jump_count", summary_cell<&RunSummary::jump_count>},
      {"collisions", summary_cell<&RunSummary::collisions>},
      {"min_pair_distance_m", summary_cell<&RunSummary::min_pair_distance_m>},
      {"min_pair_margin_m", summary_cell<&RunSummary::min_pair_margin_m>},
      {"min_obstacle_clearance_m", summary_cell<&RunSummary::min_obstacle_clearance_m>},
      {"final_V", summary_cell<&RunSummary::final_V>},
      {"final_target_distance_m", summary_cell<&RunSummary::final_target_distance_m>},
      {"converged", summary_cell<&RunSummary::converged>},
      {"time_to_converge_s", summary_cell<&RunSummary::time_to_converge_s>},
      {"contacts_robot_robot", physics_cell<&PhysicsSummary::contacts_robot_robot>},
      {"contacts_robot_obstacle", physics_cell<&PhysicsSummary::contacts_robot_obstacle>},
      {"max_penetration_m", physics_cell<&PhysicsSummary::max_penetration_m>},
      {"too_close_steps", physics_cell<&PhysicsSummary::too_close_steps>},
      {"outside_arena_steps", physics_cell<&PhysicsSummary::outside_arena_steps>},
      {"wheel_over_limit_steps", physics_cell<&PhysicsSummary::wheel_over_limit_steps>},
      {"saturation_fraction", physics_cell<&PhysicsSummary::saturation_fraction>},
      {"slip_mean_mps", physics_cell<&PhysicsSummary::slip_mean_mps>},
      {"slip_max_mps", physics_cell<&PhysicsSummary::slip_max_mps>},
      {"min_body_distance_m", physics_cell<&PhysicsSummary::min_body_distance_m>},
      {"mean_speed_mps", summary_cell<&RunSummary::mean_speed_mps>},
  };
  return columns;
}

std::vector<std::string> campaign_metric_columns() {
  std::vector<std::string> names;
  for (const auto& c : campaign_summary_columns()) names.emplace_back(c.name);
  return names;
}

std::string campaign_csv(const CampaignData& data) {
  const auto& plan = data.plan;
  std::vector<std::string> columns{"run", "cell", "replicate"};
  for (const auto& a : plan.spec.axes) columns.push_back(a.key);
  for (const char* c : {"seed", "status", "error", "success"}) columns.emplace_back(c);
  for (const auto& c : campaign_summary_columns()) columns.emplace_back(c.name);
  columns.emplace_back("run_folder");
  std::string out;
  CsvWriter csv(out, columns);
  for (const auto& rec : data.runs) {
    const RunSummary& j = rec.summary;
    csv.add(rec.run.index).add(rec.run.cell).add(rec.run.replicate);
    for (const auto& v : plan.cell_values(rec.run.cell)) csv.add(v);
    csv.add(std::to_string(rec.run.seed)).add(to_string(j.status)).add(j.error ? *j.error : std::string());
    csv.add(run_succeeded(j) ? "true" : "false");
    for (const auto& c : campaign_summary_columns()) csv.add(c.cell(j));
    csv.add(rec.dir.filename().string());
    csv.end_row();
  }
  return out;
}

std::string timings_csv(const CampaignData& data) {
  std::string out;
  CsvWriter csv(out, {"run", "cell", "status", "sim_time_s", "wall_time_s", "real_time_factor"});
  for (const auto& rec : data.runs) {
    const RunSummary& j = rec.summary;
    csv.add(rec.run.index).add(rec.run.cell).add(to_string(j.status));
    csv.add(cell_of(j.sim_time_s)).add(cell_of(j.wall_time_s)).add(cell_of(j.real_time_factor));
    csv.end_row();
  }
  return out;
}

std::string cells_csv(const CampaignData& data, const std::vector<CellStatistics>& stats) {
  std::vector<std::string> columns{"cell"};
  for (const auto& a : data.plan.spec.axes) columns.push_back(a.key);
  for (const char* c : {"runs", "successes", "success_rate", "success_rate_low95", "success_rate_high95", "failed",
                        "converged", "runs_with_collisions", "collisions", "runs_with_contacts"}) {
    columns.emplace_back(c);
  }
  for (const char* m : {"min_pair_distance_m", "time_to_converge_s", "final_target_distance_m", "saturation_fraction",
                        "mean_speed_mps", "final_V", "patrol_rate_lpm"}) {
    for (const char* q : {"n", "min", "p10", "median", "p90", "max"}) columns.push_back(std::string(m) + "_" + q);
  }
  std::string out;
  CsvWriter csv(out, columns);
  const auto add_quantiles = [&csv](const Quantiles& q) {
    csv.add(q.n);
    for (double v : {q.min, q.p10, q.median, q.p90, q.max}) {
      if (q.n > 0) {
        csv.add(v);
      } else {
        csv.add("");
      }
    }
  };
  for (const auto& s : stats) {
    csv.add(s.cell);
    for (const auto& v : s.values) csv.add(v);
    csv.add(s.runs).add(s.successes).add(s.success_rate).add(s.wilson_low).add(s.wilson_high).add(s.failed);
    csv.add(s.converged).add(s.runs_with_collisions).add(s.collisions).add(s.runs_with_contacts);
    add_quantiles(s.min_pair_distance_m);
    add_quantiles(s.time_to_converge_s);
    add_quantiles(s.final_target_distance_m);
    add_quantiles(s.saturation_fraction);
    add_quantiles(s.mean_speed_mps);
    add_quantiles(s.final_V);
    add_quantiles(s.patrol_rate_lpm);
    csv.end_row();
  }
  return out;
}

namespace {

std::string median_cell(const Quantiles& q) { return q.n == 0 ? std::string("-") : num4(q.median); }

// The "Controllers side by side" section of report.md.
std::string controller_table(const CampaignData& data, const ControllerComparison& cmp) {
  const auto& axes = data.plan.spec.axes;
  const bool physics = data.plan.spec.mode == RunMode::Physics;
  std::ostringstream o;
  o << "## Controllers side by side\n\n";
  o << "One row per cell of the other swept keys, one group of columns per value of `controller.type`: successes "
       "(n/N), "
    << (physics ? "runs with contacts, " : "")
    << "runs with barrier collisions, and medians over the "
       "completed runs of min_pair_distance_m, time_to_converge_s (converged runs), "
    << (physics ? "saturation_fraction " : "")
    << "mean_speed_mps (the mean speed of the points P) and the patrol rate (laps per minute of each P about "
       "metrics.laps_center_m, absolute, averaged over the robots); - : no value. The figures below plot them "
       "against the other swept key (or the row number #).\n\n| # |";
  if (cmp.other_axes.empty()) o << " cells |";
  for (std::size_t a : cmp.other_axes) o << " " << md_cell(axes[a].key) << " |";
  for (const auto& c : cmp.controllers) {
    const std::string n = md_cell(c);
    o << " " << n << ": success |";
    if (physics) o << " " << n << ": contacts |";
    o << " " << n << ": collisions | " << n << ": min pair dist. (m) | " << n << ": t converge (s) |";
    if (physics) o << " " << n << ": saturation |";
    o << " " << n << ": speed (m/s) | " << n << ": laps/min |";
  }
  o << "\n|---:|";
  for (std::size_t k = 0; k < std::max<std::size_t>(1, cmp.other_axes.size()); ++k) o << "---:|";
  for (std::size_t c = 0; c < cmp.controllers.size(); ++c)
    o << (physics ? "---:|---:|---:|---:|---:|---:|---:|---:|" : "---:|---:|---:|---:|---:|---:|");
  o << "\n";
  for (std::size_t r = 0; r < cmp.rows.size(); ++r) {
    const auto& row = cmp.rows[r];
    o << "| " << r + 1 << " |";
    if (cmp.other_axes.empty()) o << " " << md_cell(row.label) << " |";
    for (const auto& v : row.values) o << " " << md_cell(v) << " |";
    for (const auto& g : row.groups) {
      o << " " << g.successes << "/" << g.runs << " |";
      if (physics) o << " " << g.runs_with_contacts << " |";
      o << " " << g.runs_with_collisions << " | " << median_cell(g.min_pair_distance_m) << " | "
        << median_cell(g.time_to_converge_s) << " |";
      if (physics) o << " " << median_cell(g.saturation_fraction) << " |";
      o << " " << median_cell(g.mean_speed_mps) << " | " << median_cell(g.patrol_rate_lpm) << " |";
    }
    o << "\n";
  }
  o << "\n";
  return o.str();
}

}  // namespace

std::string campaign_report(const CampaignData& data, const std::vector<CellStatistics>& stats,
                            const std::vector<ReportFigure>& figures) {
  const auto& plan = data.plan;
  const auto& spec = plan.spec;
  std::string scenario_name = plan.scenario_file;
  if (!data.runs.empty()) scenario_name = data.runs.front().summary.scenario;
  std::ostringstream o;
  o << "# Campaign report: " << md_cell(scenario_name) << "\n\n";
  o << "- Scenario file: `" << plan.scenario_file << "` (mode " << to_string(spec.mode) << ")\n";
  o << "- Plan hash: `" << plan.hash << "`; base seed " << spec.base_seed << "; " << spec.runs_per_cell
    << " run(s) per cell; " << plan.cell_count << " cell(s); " << plan.run_count() << " run(s)\n";
  if (spec.axes.empty()) {
    o << "- Swept: nothing (one cell)\n";
  } else {
    o << "- Swept:";
    for (std::size_t a = 0; a < spec.axes.size(); ++a) {
      o << (a ? ";" : "") << " `" << spec.axes[a].key << "` =";
      for (std::size_t v = 0; v < spec.axes[a].values.size(); ++v)
        o << (v ? ", " : " ") << md_cell(spec.axes[a].values[v]);
    }
    o << "\n";
  }
  if (spec.perturb_pose_sigma_m > 0 || spec.perturb_heading_sigma_rad > 0) {
    o << "- Initial poses perturbed by Gaussian noise: sigma " << common::run_file_number(spec.perturb_pose_sigma_m)
      << " m on x and y, " << common::run_file_number(spec.perturb_heading_sigma_rad) << " rad on the heading\n";
  } else {
    o << "- Initial poses: as in the scenario\n";
  }
  o << "- A run is a success when it completed (status ok), converged (every robot's first-order distance to its "
       "target set, |p_r| / |grad p_r|, at most timing.convergence_tolerance_m";
  if (!data.runs.empty() && data.runs.front().summary.convergence_tolerance_m) {
    o << " = " << common::run_file_number(*data.runs.front().summary.convergence_tolerance_m) << " m";
  }
  o << ", for the last 5 % of the run or longer), had no collisions (barrier sign changes) and, "
       "in physics mode, no robot-robot or robot-obstacle contacts.\n";
  std::size_t v_verdict = 0;
  for (const auto& s : stats) v_verdict += s.v_verdict_runs;
  if (v_verdict > 0) {
    o << "- **" << v_verdict
      << " run(s) were judged by an older hybridnav, on V < metrics.convergence_v_tolerance "
         "(the polynomials' units) rather than in metres: rerun them for a verdict "
         "in metres.**\n";
  }
  o << "- Quantiles interpolate linearly between order statistics; min_pair_distance_m is taken over the completed "
       "runs, time_to_converge_s over the converged ones (n says how many).\n\n";

  o << "## Overview\n\n| cell |";
  for (const auto& a : spec.axes) o << " " << md_cell(a.key) << " |";
  o << " runs | successes | success rate (95 % CI) | failed | converged | runs with collisions | collisions |";
  const bool physics = spec.mode == RunMode::Physics;
  if (physics) o << " runs with contacts |";
  o << "\n|---:|";
  for (std::size_t a = 0; a < spec.axes.size(); ++a) o << "---:|";
  o << "---:|---:|---:|---:|---:|---:|---:|";
  if (physics) o << "---:|";
  o << "\n";
  for (const auto& s : stats) {
    o << "| " << s.cell << " |";
    for (const auto& v : s.values) o << " " << md_cell(v) << " |";
    o << " " << s.runs << " | " << s.successes << " | " << percent1(s.success_rate) << " %"
      << " (" << percent1(s.wilson_low) << "-" << percent1(s.wilson_high) << " %"
      << ") | " << s.failed << " | " << s.converged << " | " << s.runs_with_collisions << " | " << s.collisions << " |";
    if (physics) o << " " << s.runs_with_contacts << " |";
    o << "\n";
  }
  o << "\n";
  for (const auto& s : stats) {
    o << "## Cell " << s.cell;
    if (!spec.axes.empty()) {
      o << ":";
      for (std::size_t a = 0; a < spec.axes.size(); ++a)
        o << (a ? ", " : " ") << spec.axes[a].key << " = " << md_cell(s.values[a]);
    }
    o << "\n\n";
    o << s.runs << " run(s), " << s.successes << " success(es) (" << percent1(s.success_rate) << " %"
      << "), " << s.failed << " failed, " << s.runs_with_collisions << " with collisions (" << s.collisions
      << " in all).\n\n";
    o << "| metric | n | min | 10 % | median | 90 % | max |\n|---|---:|---:|---:|---:|---:|---:|\n";
    for (const auto& [name, q] :
         {std::pair<const char*, const Quantiles*>{"min_pair_distance_m", &s.min_pair_distance_m},
          {"time_to_converge_s", &s.time_to_converge_s},
          {"final_target_distance_m", &s.final_target_distance_m}}) {
      o << "| " << name << " | " << q->n;
      if (q->n == 0) {
        o << " | - | - | - | - | - |\n";
      } else {
        o << " | " << num4(q->min) << " | " << num4(q->p10) << " | " << num4(q->median) << " | " << num4(q->p90)
          << " | " << num4(q->max) << " |\n";
      }
    }
    o << "\n";
    if (!s.failure_reasons.empty()) {
      o << "Failures:\n\n";
      for (std::size_t k = 0; k < s.failure_reasons.size() && k < 5; ++k) {
        o << "- " << s.failure_reasons[k].second << " x " << md_cell(s.failure_reasons[k].first) << "\n";
      }
      if (s.failure_reasons.size() > 5) o << "- ... and " << s.failure_reasons.size() - 5 << " other reason(s)\n";
      o << "\n";
    }
  }
  if (const auto cmp = controller_comparison(data)) o << controller_table(data, *cmp);
  if (!figures.empty()) {
    o << "## Figures\n\n";
    for (const auto& f : figures) o << "![" << f.title << "](" << f.file << ")\n\n";
  }
  o << "Per-run values: `campaign.csv`; per-cell statistics: `cells.csv`; wall-clock times: `timings.csv`.\n";
  return o.str();
}

void prepare_merge_output(const CampaignData& data, const fs::path& out) {
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw std::runtime_error("cannot create " + out.string() + ": " + ec.message());
  if (fs::exists(out / "plan.json", ec)) {
    std::string hash;
    try {
      hash = read_plan_file(out / "plan.json").plan_hash;
    } catch (const std::exception&) {
      hash = "unreadable";
    }
    if (hash != data.plan.hash) {
      throw std::runtime_error("--out " + out.string() + " holds another campaign (plan hash " + hash +
                               "; merging plan hash " + data.plan.hash + "); choose another --out");
    }
  } else {
    write_file_atomically(out / "scenario.yaml", data.plan.scenario_text);
    write_file_atomically(out / "plan.json", plan_to_json(data.plan).dump(1) + "\n");
  }
}

void write_campaign_tables(const CampaignData& data, const fs::path& out, const std::vector<ReportFigure>& figures) {
  prepare_merge_output(data, out);
  const auto stats = cell_statistics(data);
  write_file_atomically(out / "campaign.csv", campaign_csv(data));
  write_file_atomically(out / "cells.csv", cells_csv(data, stats));
  write_file_atomically(out / "timings.csv", timings_csv(data));
  write_file_atomically(out / "report.md", campaign_report(data, stats, figures));
}

}  // namespace hybridnav::engine
