#include "engine/campaigns/campaign_collect.hpp"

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
        const PlanFile pf = read_plan_file(d / "plan.json");
        const std::string& stored = pf.plan_hash;
        CampaignPlan plan = make_plan(common::read_text_file(d / "scenario.yaml"), pf.scenario_file, pf.spec());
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
          throw std::runtime_error("belongs to another campaign (plan hash " + h + ", expected " + data.plan.hash +
                                   ")");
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
    problems.push_back(std::to_string(duplicated.size()) +
                       " run(s) are present more than once (overlapping shards, "
                       "or a shard's folder given twice): " +
                       format_ranges(index_ranges(duplicated)));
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
      problems.push_back(std::to_string(unfinished) +
                         " unfinished run folder(s) (*.tmp) were found: a sweep was "
                         "interrupted or is still running");
    }
    problems.push_back(
        "finish the missing runs (rerun the shard's hybridnav sweep command: it resumes), or pass "
        "every shard's folder, then merge again");
  }
  if (!problems.empty()) fail("cannot merge the campaign (plan hash " + data.plan.hash + "):");
  for (auto& [i, r] : records) data.runs.push_back(std::move(r));
  return data;
}

}  // namespace hybridnav::engine
