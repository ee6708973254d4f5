#include "engine/campaigns/campaign_merge.hpp"

#include "common/number_text.hpp"
#include "engine/campaigns/campaign_runner.hpp"
#include "engine/run_output.hpp"
#include "common/sample_quantile.hpp"
#include "common/text_file.hpp"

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

// Runs of consecutive indices (first, last) of sorted indices.
std::vector<std::pair<std::size_t, std::size_t>> index_ranges(const std::vector<std::size_t>& sorted) {
  std::vector<std::pair<std::size_t, std::size_t>> ranges;
  for (std::size_t i : sorted) {
    if (!ranges.empty() && ranges.back().second + 1 == i) {
      ranges.back().second = i;
    } else {
      ranges.emplace_back(i, i);
    }
  }
  return ranges;
}

// "0, 3-5, 9" (at most `limit` items, then "... (N more)").
std::string format_ranges(const std::vector<std::pair<std::size_t, std::size_t>>& ranges, std::size_t limit = 20) {
  std::string out;
  for (std::size_t k = 0; k < ranges.size(); ++k) {
    if (k == limit) {
      std::size_t rest = 0;
      for (std::size_t r = k; r < ranges.size(); ++r) rest += ranges[r].second - ranges[r].first + 1;
      return out + ", ... (" + std::to_string(rest) + " more)";
    }
    if (!out.empty()) out += ", ";
    out += std::to_string(ranges[k].first);
    if (ranges[k].second > ranges[k].first) out += "-" + std::to_string(ranges[k].second);
  }
  return out;
}

// When the missing runs are exactly whole shards i/n of some n (2..64), names them.
std::string shard_hint(const std::vector<std::pair<std::size_t, std::size_t>>& missing, std::size_t total) {
  if (missing.empty() || total < 4 || total > 10000000) return "";
  std::vector<char> is_missing(total, 0);
  for (const auto& [first, last] : missing) std::fill(is_missing.begin() + first, is_missing.begin() + last + 1, 1);
  for (std::size_t n = 2; n <= 64 && 2 * n <= total; ++n) {
    std::vector<std::size_t> class_missing(n, 0), class_size(n, 0);
    for (std::size_t i = 0; i < total; ++i) {
      ++class_size[i % n];
      class_missing[i % n] += is_missing[i];
    }
    bool whole = true;
    std::vector<std::size_t> shards;
    for (std::size_t r = 0; r < n && whole; ++r) {
      if (class_missing[r] == 0) continue;
      if (class_missing[r] != class_size[r]) whole = false;
      shards.push_back(r);
    }
    if (whole && shards.size() < n) {
      std::string s = shards.size() == 1 ? "all runs of shard " : "all runs of shards ";
      for (std::size_t k = 0; k < shards.size(); ++k) {
        if (k) s += k + 1 == shards.size() ? " and " : ", ";
        s += std::to_string(shards[k]) + "/" + std::to_string(n);
      }
      return s;
    }
  }
  return "";
}

// Summary values as CSV cells: empty for null or absent, numbers in their shortest round-trip form.
std::string cell_of(double v) { return std::isfinite(v) ? format_number(v) : std::string(); }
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

std::optional<double> finite_value(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? v : std::nullopt;
}

// The patrol rate of a run: |laps per minute| of each P, averaged over the robots (none: no laps).
std::optional<double> patrol_rate_lpm(const RunSummary& j) {
  if (j.laps_per_minute.empty()) return std::nullopt;
  double sum = 0.0;
  for (double l : j.laps_per_minute) sum += std::abs(l);
  return sum / static_cast<double>(j.laps_per_minute.size());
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

CampaignData collect_campaign(const std::vector<fs::path>& dirs) {
  if (dirs.empty()) throw CampaignMergeError("no campaign folders given");
  std::vector<std::string> problems;
  {
    std::set<std::string> seen;
    for (const auto& d : dirs) {
      std::error_code ec;
      const std::string canon = fs::weakly_canonical(d, ec).string();
      if (!seen.insert(ec ? d.string() : canon).second) {
        problems.push_back("the folder " + d.string() + " is given more than once");
      }
    }
  }
  struct Folder {
    fs::path dir;
    std::optional<CampaignPlan> plan;
  };
  std::vector<Folder> folders;
  for (const auto& d : dirs) {
    Folder f{d, std::nullopt};
    std::error_code ec;
    if (!fs::is_directory(d, ec)) {
      problems.push_back(d.string() + " is not a folder");
    } else if (!fs::exists(d / "plan.json", ec)) {
      problems.push_back(d.string() + " has no plan.json: it is not a campaign folder written by hybridnav sweep");
    } else {
      try {
        const auto pj = read_json_file(d / "plan.json");
        const std::string stored = pj.value("plan_hash", std::string());
        CampaignPlan plan = make_plan(common::read_text_file(d / "scenario.yaml"), pj.value("scenario_file", std::string()),
                                      spec_from_json(pj));
        if (plan.hash != stored) {
          problems.push_back(d.string() + "/plan.json (plan hash " + stored + ") does not match " + d.string() +
                             "/scenario.yaml (which gives plan hash " + plan.hash + "): the folder was edited");
        } else {
          f.plan = std::move(plan);
        }
      } catch (const std::exception& e) {
        problems.push_back(d.string() + ": cannot read the campaign plan: " + e.what());
      }
    }
    folders.push_back(std::move(f));
  }
  auto fail = [&](const std::string& headline) {
    std::string msg = headline;
    for (const auto& p : problems) msg += "\n  " + p;
    throw CampaignMergeError(msg);
  };
  if (!problems.empty()) fail("cannot merge:");
  {
    std::set<std::string> hashes;
    for (const auto& f : folders) hashes.insert(f.plan->hash);
    if (hashes.size() > 1) {
      for (const auto& f : folders) {
        const auto& p = *f.plan;
        problems.push_back(f.dir.string() + ": plan hash " + p.hash + " (" + p.scenario_file + ", " +
                           std::to_string(p.run_count()) + " runs, --seed " + std::to_string(p.spec.base_seed) + ", " +
                           to_string(p.spec.mode) + ")");
      }
      fail("the folders belong to different campaigns (mismatched plan hashes); merge only the shards of one sweep:");
    }
  }
  CampaignData data;
  data.plan = *folders.front().plan;
  const std::size_t total = data.plan.run_count();
  // Only the runs found: a plan may have up to 10^9 runs (issue 27: dense arrays took 6 GB and more).
  std::map<std::size_t, std::vector<fs::path>> where;
  std::map<std::size_t, CampaignRunRecord> records;
  std::size_t unfinished = 0;
  for (const auto& f : folders) {
    const fs::path runs = f.dir / "runs";
    std::error_code ec;
    if (!fs::is_directory(runs, ec)) continue;
    std::vector<fs::path> entries;
    for (const auto& e : fs::directory_iterator(runs, ec)) entries.push_back(e.path());
    std::sort(entries.begin(), entries.end());
    for (const auto& p : entries) {
      const std::string name = p.filename().string();
      if (name.size() > 4 && name.ends_with(".tmp")) {
        ++unfinished;
        continue;
      }
      if (name.empty() || !std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; })) continue;
      if (!fs::is_directory(p, ec)) continue;
      std::size_t index = 0;
      const auto res = std::from_chars(name.data(), name.data() + name.size(), index);
      if (res.ec != std::errc()) continue;
      if (index >= total) {
        problems.push_back(p.string() + ": run " + std::to_string(index) + " is not in the plan (" +
                           std::to_string(total) + " runs)");
        continue;
      }
      try {
        if (!fs::exists(p / "run.json", ec)) throw std::runtime_error("no run.json (an incomplete run folder)");
        const auto rj = read_json_file(p / "run.json");
        const std::string h = rj.value("plan_hash", std::string());
        if (h != data.plan.hash) {
          throw std::runtime_error("belongs to another campaign (plan hash " + h + ", expected " + data.plan.hash + ")");
        }
        if (!rj.contains("index") || !rj["index"].is_number_unsigned() || rj["index"].get<std::size_t>() != index) {
          throw std::runtime_error("run.json names another run index");
        }
        CampaignRunRecord rec;
        rec.run = data.plan.run(index);
        rec.summary = read_run_summary(p / "summary.json");
        // Not used by the tables; dropping them keeps large campaigns small in memory.
        rec.summary.jumps = {};
        rec.summary.obstacle_clearance = {};
        rec.summary.laps = {};
        rec.summary.warnings = {};
        rec.dir = p;
        where[index].push_back(p);
        records.emplace(index, std::move(rec));
      } catch (const std::exception& e) {
        const std::string what = e.what();  // a summary's error already names its file
        problems.push_back(what.starts_with(p.string()) ? what : p.string() + ": " + what);
      }
    }
  }
  std::vector<std::size_t> duplicated;
  for (const auto& [i, found] : where) {
    if (found.size() > 1) duplicated.push_back(i);
  }
  std::vector<std::pair<std::size_t, std::size_t>> missing;  // ranges of the indices not found
  {
    std::size_t next = 0;
    for (const auto& [i, found] : where) {
      if (i > next) missing.emplace_back(next, i - 1);
      next = i + 1;
    }
    if (next < total) missing.emplace_back(next, total - 1);
  }
  if (!duplicated.empty()) {
    problems.push_back(std::to_string(duplicated.size()) + " run(s) are present more than once (overlapping shards, "
                       "or a shard's folder given twice): " + format_ranges(index_ranges(duplicated)));
    for (std::size_t k = 0; k < duplicated.size() && k < 10; ++k) {
      std::string line = "run " + std::to_string(duplicated[k]) + " is in";
      const auto& found = where[duplicated[k]];
      for (std::size_t w = 0; w < found.size(); ++w) line += (w ? " and " : " ") + found[w].string();
      problems.push_back(line);
    }
    if (duplicated.size() > 10) problems.push_back("... and " + std::to_string(duplicated.size() - 10) + " more");
  }
  if (!missing.empty()) {
    std::string line = std::to_string(total - where.size()) + " of " + std::to_string(total) +
                       " planned runs are missing: " + format_ranges(missing);
    const std::string hint = shard_hint(missing, total);
    if (!hint.empty()) line += " (" + hint + ")";
    problems.push_back(line);
    if (unfinished > 0) {
      problems.push_back(std::to_string(unfinished) + " unfinished run folder(s) (*.tmp) were found: a sweep was "
                         "interrupted or is still running");
    }
    problems.push_back("finish the missing runs (rerun the shard's hybridnav sweep command: it resumes), or pass "
                       "every shard's folder, then merge again");
  }
  if (!problems.empty()) fail("cannot merge the campaign (plan hash " + data.plan.hash + "):");
  for (auto& [i, r] : records) data.runs.push_back(std::move(r));
  return data;
}

Quantiles quantiles(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double x) { return !std::isfinite(x); }), values.end());
  Quantiles q;
  q.n = values.size();
  if (values.empty()) return q;
  std::sort(values.begin(), values.end());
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

const std::vector<SummaryColumn>& campaign_summary_columns() {
  static const std::vector<SummaryColumn> columns = {
      {"controller",
       [](const RunSummary& s) { return s.controller ? std::string(controller::to_string(*s.controller)) : std::string(); }},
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
       "(n/N), " << (physics ? "runs with contacts, " : "") << "runs with barrier collisions, and medians over the "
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
  for (std::size_t c = 0; c < cmp.controllers.size(); ++c) o << (physics ? "---:|---:|---:|---:|---:|---:|---:|---:|" : "---:|---:|---:|---:|---:|---:|");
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
      for (std::size_t v = 0; v < spec.axes[a].values.size(); ++v) o << (v ? ", " : " ") << md_cell(spec.axes[a].values[v]);
    }
    o << "\n";
  }
  if (spec.perturb_pose_sigma_m > 0 || spec.perturb_heading_sigma_rad > 0) {
    o << "- Initial poses perturbed by Gaussian noise: sigma " << format_number(spec.perturb_pose_sigma_m)
      << " m on x and y, " << format_number(spec.perturb_heading_sigma_rad) << " rad on the heading\n";
  } else {
    o << "- Initial poses: as in the scenario\n";
  }
  o << "- A run is a success when it completed (status ok), converged (every robot's first-order distance to its "
       "target set, |p_r| / |grad p_r|, at most timing.convergence_tolerance_m";
  if (!data.runs.empty() && data.runs.front().summary.convergence_tolerance_m) {
    o << " = " << format_number(*data.runs.front().summary.convergence_tolerance_m) << " m";
  }
  o << ", for the last 5 % of the run or longer), had no collisions (barrier sign changes) and, "
       "in physics mode, no robot-robot or robot-obstacle contacts.\n";
  std::size_t v_verdict = 0;
  for (const auto& s : stats) v_verdict += s.v_verdict_runs;
  if (v_verdict > 0) {
    o << "- **" << v_verdict << " run(s) were judged by an older hybridnav, on V < metrics.convergence_v_tolerance "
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
    o << " " << s.runs << " | " << s.successes << " | " << percent1(s.success_rate) << " %" << " ("
      << percent1(s.wilson_low) << "-" << percent1(s.wilson_high) << " %" << ") | " << s.failed << " | "
      << s.converged << " | " << s.runs_with_collisions << " | " << s.collisions << " |";
    if (physics) o << " " << s.runs_with_contacts << " |";
    o << "\n";
  }
  o << "\n";
  for (const auto& s : stats) {
    o << "## Cell " << s.cell;
    if (!spec.axes.empty()) {
      o << ":";
      for (std::size_t a = 0; a < spec.axes.size(); ++a) o << (a ? ", " : " ") << spec.axes[a].key << " = " << md_cell(s.values[a]);
    }
    o << "\n\n";
    o << s.runs << " run(s), " << s.successes << " success(es) (" << percent1(s.success_rate) << " %" << "), "
      << s.failed << " failed, " << s.runs_with_collisions << " with collisions (" << s.collisions << " in all).\n\n";
    o << "| metric | n | min | 10 % | median | 90 % | max |\n|---|---:|---:|---:|---:|---:|---:|\n";
    for (const auto& [name, q] : {std::pair<const char*, const Quantiles*>{"min_pair_distance_m", &s.min_pair_distance_m},
                                  {"time_to_converge_s", &s.time_to_converge_s},
                                  {"final_target_distance_m", &s.final_target_distance_m}}) {
      o << "| " << name << " | " << q->n;
      if (q->n == 0) {
        o << " | - | - | - | - | - |\n";
      } else {
        o << " | " << num4(q->min) << " | " << num4(q->p10) << " | " << num4(q->median) << " | " << num4(q->p90) << " | "
          << num4(q->max) << " |\n";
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

int success_plot_axis(const CampaignPlan& plan, const std::string& x_key) {
  const auto& axes = plan.spec.axes;
  if (!x_key.empty()) {
    for (std::size_t a = 0; a < axes.size(); ++a) {
      if (axes[a].key == x_key) return static_cast<int>(a);
    }
    std::string keys;
    for (const auto& a : axes) keys += (keys.empty() ? "" : ", ") + a.key;
    throw std::invalid_argument("--plot-x " + x_key + " is not a swept key (swept: " + (keys.empty() ? "none" : keys) + ")");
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
    if (j.physics && (j.physics->contacts_robot_robot > 0 || j.physics->contacts_robot_obstacle > 0)) ++g.runs_with_contacts;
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

void prepare_merge_output(const CampaignData& data, const fs::path& out) {
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw std::runtime_error("cannot create " + out.string() + ": " + ec.message());
  if (fs::exists(out / "plan.json", ec)) {
    std::string hash;
    try {
      hash = read_json_file(out / "plan.json").value("plan_hash", std::string());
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
