#include "engine/campaigns/campaign_plan.hpp"

#include "common/text_file.hpp"
#include "engine/run_output.hpp"

#include <charconv>
#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>

namespace hybridnav::engine {

namespace {

constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
constexpr std::size_t kMaxRuns = 1000000000;
constexpr std::size_t kMaxListedRuns = 100000;

// "len:bytes" so that no value can be confused with the next field.
void put_field(std::string& out, std::string_view name, std::string_view value) {
  out += name;
  out += '=';
  out += std::to_string(value.size());
  out += ':';
  out += value;
  out += '\n';
}

std::string trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t')) --e;
  return std::string(s.substr(b, e - b));
}

std::optional<std::uint64_t> parse_u64(std::string_view s) {
  std::uint64_t v = 0;
  if (s.empty()) return std::nullopt;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (res.ec != std::errc() || res.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

}  // namespace

SweepAxis parse_sweep_axis(std::string_view text) {
  const auto eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw std::invalid_argument("--set '" + std::string(text) + "' is not of the form KEY=V1,V2,...");
  }
  SweepAxis axis;
  axis.key = trim(text.substr(0, eq));
  if (axis.key.empty()) throw std::invalid_argument("--set '" + std::string(text) + "' has an empty key");
  const std::string_view list = text.substr(eq + 1);
  int depth = 0;
  char quote = 0;
  std::string current;
  auto flush = [&]() {
    std::string v = trim(current);
    if (v.empty()) {
      throw std::invalid_argument("--set '" + std::string(text) +
                                  "' has an empty value (values are separated by commas)");
    }
    axis.values.push_back(std::move(v));
    current.clear();
  };
  for (char c : list) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '\'' || c == '"') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == ',' && depth == 0) {
      flush();
      continue;
    }
    current.push_back(c);
  }
  if (quote || depth != 0) {
    throw std::invalid_argument("--set '" + std::string(text) + "' has an unbalanced quote or bracket");
  }
  flush();
  return axis;
}

std::uint64_t campaign_run_seed(std::uint64_t base_seed, std::uint64_t index) {
  return common::splitmix64_mix(base_seed + (index + 1) * kGolden);
}

std::string hex64(std::uint64_t v) {
  static const char* digits = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i) {
    s[static_cast<std::size_t>(i)] = digits[v & 0xF];
    v >>= 4;
  }
  return s;
}

PlannedRun CampaignPlan::run(std::size_t index) const {
  if (index >= run_count()) {
    throw std::out_of_range("run " + std::to_string(index) + " is not in the plan (it has " +
                            std::to_string(run_count()) + " runs)");
  }
  PlannedRun r;
  r.index = index;
  r.cell = index / spec.runs_per_cell;
  r.replicate = index % spec.runs_per_cell;
  r.seed = campaign_run_seed(spec.base_seed, index);
  return r;
}

std::vector<std::size_t> CampaignPlan::cell_coordinates(std::size_t cell) const {
  std::vector<std::size_t> coords(spec.axes.size(), 0);
  for (std::size_t a = spec.axes.size(); a-- > 0;) {
    const std::size_t n = spec.axes[a].values.size();
    coords[a] = cell % n;
    cell /= n;
  }
  return coords;
}

std::vector<std::string> CampaignPlan::cell_values(std::size_t cell) const {
  const auto coords = cell_coordinates(cell);
  std::vector<std::string> values;
  for (std::size_t a = 0; a < coords.size(); ++a) values.push_back(spec.axes[a].values[coords[a]]);
  return values;
}

std::vector<worlds::ScenarioOverride> CampaignPlan::cell_overrides(std::size_t cell) const {
  const auto values = cell_values(cell);
  std::vector<worlds::ScenarioOverride> out;
  for (std::size_t a = 0; a < values.size(); ++a) out.push_back({spec.axes[a].key, values[a]});
  return out;
}

std::vector<worlds::ScenarioOverride> CampaignPlan::run_overrides(std::size_t index) const {
  const PlannedRun r = run(index);
  auto out = cell_overrides(r.cell);
  out.push_back({"seed", std::to_string(r.seed)});
  return out;
}

std::string CampaignPlan::canonical_text() const {
  std::string t = "hybridnav campaign plan v1\n";
  put_field(t, "scenario_file", scenario_file);
  put_field(t, "scenario_text", scenario_text);
  put_field(t, "mode", to_string(spec.mode));
  put_field(t, "base_seed", std::to_string(spec.base_seed));
  put_field(t, "runs_per_cell", std::to_string(spec.runs_per_cell));
  put_field(t, "perturb_pose_sigma_m", common::run_file_number(spec.perturb_pose_sigma_m));
  put_field(t, "perturb_heading_sigma_rad", common::run_file_number(spec.perturb_heading_sigma_rad));
  put_field(t, "axes", std::to_string(spec.axes.size()));
  for (const auto& axis : spec.axes) {
    put_field(t, "key", axis.key);
    put_field(t, "values", std::to_string(axis.values.size()));
    for (const auto& v : axis.values) put_field(t, "value", v);
  }
  return t;
}

CampaignPlan make_plan(std::string scenario_text, std::string scenario_file, SweepSettings spec) {
  if (spec.runs_per_cell < 1) throw std::invalid_argument("--runs must be at least 1");
  for (double s : {spec.perturb_pose_sigma_m, spec.perturb_heading_sigma_rad}) {
    if (!std::isfinite(s) || s < 0) throw std::invalid_argument("perturbation sigmas must be finite and >= 0");
  }
  std::set<std::string> keys;
  std::size_t cells = 1;
  for (const auto& axis : spec.axes) {
    if (axis.key.empty()) throw std::invalid_argument("--set with an empty key");
    if (axis.key == "seed") {
      throw std::invalid_argument(
          "--set seed=...: the seed of each run is derived from --seed and the run index; "
          "use --runs for more seeds per cell");
    }
    if (!keys.insert(axis.key).second) {
      throw std::invalid_argument("--set " + axis.key + " is given twice; list all its values in one --set " +
                                  axis.key + "=V1,V2,...");
    }
    if (axis.values.empty()) throw std::invalid_argument("--set " + axis.key + " has no values");
    std::set<std::string> seen;
    for (const auto& v : axis.values) {
      if (!seen.insert(v).second) throw std::invalid_argument("--set " + axis.key + " lists the value " + v + " twice");
    }
    if (cells > kMaxRuns / axis.values.size()) throw std::invalid_argument("the grid has more than 10^9 cells");
    cells *= axis.values.size();
  }
  if (cells > kMaxRuns / spec.runs_per_cell) throw std::invalid_argument("the campaign has more than 10^9 runs");
  CampaignPlan plan;
  plan.scenario_text = std::move(scenario_text);
  plan.scenario_file = std::move(scenario_file);
  plan.spec = std::move(spec);
  plan.cell_count = cells;
  plan.hash = hex64(common::fnv1a64(plan.canonical_text()));
  return plan;
}

void validate_plan_scenarios(const CampaignPlan& plan) {
  const auto first = plan.cell_overrides(0);
  auto check = [&](const std::vector<worlds::ScenarioOverride>& overrides, const std::string& what) {
    try {
      (void)worlds::load_scenario_text(plan.scenario_text, plan.scenario_file, overrides);
    } catch (const worlds::ScenarioError& e) {
      auto diags = e.diagnostics();
      if (!what.empty()) {
        for (auto& d : diags) d.message = "with --set " + what + ": " + d.message;
      }
      throw worlds::ScenarioError(std::move(diags));
    }
  };
  check(first, "");
  for (std::size_t a = 0; a < plan.spec.axes.size(); ++a) {
    const auto& axis = plan.spec.axes[a];
    for (std::size_t v = 1; v < axis.values.size(); ++v) {
      auto overrides = first;
      overrides[a].value = axis.values[v];
      check(overrides, axis.key + "=" + axis.values[v]);
    }
  }
}

template <>
struct JsonTable<SweepAxis> {
  static const JsonFieldTable<SweepAxis>& get();
};
template <>
struct JsonTable<PlanCell> {
  static const JsonFieldTable<PlanCell>& get();
};
template <>
struct JsonTable<PlannedRun> {
  static const JsonFieldTable<PlannedRun>& get();
};
template <>
struct JsonTable<PlanFile> {
  static const JsonFieldTable<PlanFile>& get();
};

namespace {
constexpr std::string_view kPlanFormats[] = {"hybridnav-campaign-plan/1"};
constexpr auto kRequired = JsonPresence::Required;
}  // namespace

const JsonFieldTable<SweepAxis>& JsonTable<SweepAxis>::get() {
  using T = SweepAxis;
  static const JsonFieldTable<T> table{{
      json_field("key", &T::key, "", kRequired, "the swept scenario key (`--set KEY=...`)"),
      json_field("values", &T::values, "", kRequired, "its values, as YAML text, in the order given"),
  }};
  return table;
}

const JsonFieldTable<PlanCell>& JsonTable<PlanCell>::get() {
  using T = PlanCell;
  static const JsonFieldTable<T> table{{
      json_field("cell", &T::cell, "", kRequired, "the cell's index (the first axis varies slowest)"),
      json_custom_field<T>(
          "parameters", "object of texts", "", kRequired, "each swept key's value text in this cell",
          [](const T& t) -> std::optional<nlohmann::json> {
            nlohmann::json j = nlohmann::json::object();
            for (const auto& [k, v] : t.parameters) j[k] = v;
            return j;
          },
          [](const nlohmann::json* v, const JsonPlace& at, T& t) {
            if (!v->is_object()) at.fail("is not a JSON object (" + std::string(v->type_name()) + ")");
            for (auto it = v->begin(); it != v->end(); ++it) {
              t.parameters[it.key()] = json_detail::read_text(it.value(), at.child(it.key()));
            }
          }),
  }};
  return table;
}

const JsonFieldTable<PlannedRun>& JsonTable<PlannedRun>::get() {
  using T = PlannedRun;
  static const JsonFieldTable<T> table{{
      json_field("index", &T::index, "", kRequired, "the run's index: cell * runs_per_cell + replicate"),
      json_field("cell", &T::cell, "", kRequired, "its cell"),
      json_field("replicate", &T::replicate, "", kRequired, "its replicate within the cell"),
      json_field("seed", &T::seed, "", kRequired, "its seed: seed_function of the index"),
  }};
  return table;
}

const JsonFieldTable<PlanFile>& JsonTable<PlanFile>::get() {
  using T = PlanFile;
  static const JsonFieldTable<T> table{
      {
          json_word_field("format", &T::format, kPlanFormats, "a plan format", "the file's format and version"),
          json_field("plan_hash", &T::plan_hash, "", kRequired,
                     "16 hex digits identifying the campaign (shards, resumed runs and merges check it)"),
          json_field("hash_function", &T::hash_function, "", kRequired, "how plan_hash is taken"),
          json_field("scenario_file", &T::scenario_file, "", kRequired, "the scenario's file name (without folders)"),
          json_field("scenario_fnv1a64", &T::scenario_fnv1a64, "", kRequired,
                     "16 hex digits: FNV-1a 64 of the scenario's bytes (scenario.yaml beside plan.json)"),
          json_field("mode", &T::mode, "", kRequired, "the runs' mode"),
          json_field("base_seed", &T::base_seed, "", kRequired, "`--seed`"),
          json_field("seed_function", &T::seed_function, "", kRequired, "how each run's seed follows from base_seed"),
          json_field("runs_per_cell", &T::runs_per_cell, "", kRequired, "`--runs`: seeds per cell"),
          json_field("perturb_pose_sigma_m", &T::perturb_pose_sigma_m, "m", kRequired,
                     "sigma of the Gaussian added to each robot's initial x_m and y_m"),
          json_field("perturb_heading_sigma_rad", &T::perturb_heading_sigma_rad, "rad", kRequired,
                     "sigma of the Gaussian added to each initial theta_rad"),
          json_field("axes", &T::axes, "", kRequired, "the grid's axes, the first varying slowest"),
          json_field("cell_count", &T::cell_count, "", kRequired, "the product of the axes' value counts"),
          json_field("run_count", &T::run_count, "", kRequired, "cell_count * runs_per_cell"),
          json_field("cells", &T::cells, "", kRequired, "every cell"),
          json_field("runs", &T::runs, "", kRequired, "every run (empty for plans of more than 100000 runs)"),
      },
      // The counts are not checked against each other here: the plan hash, taken again of the
      // spec and scenario.yaml, names an edited file ("does not match").
      [](const T& p, const JsonPlace& at) {
        if (p.runs_per_cell < 1) at.child("runs_per_cell").fail("must be at least 1");
      }};
  return table;
}

SweepSettings PlanFile::spec() const {
  SweepSettings s;
  s.axes = axes;
  s.runs_per_cell = runs_per_cell;
  s.base_seed = base_seed;
  s.mode = mode;
  s.perturb_pose_sigma_m = perturb_pose_sigma_m;
  s.perturb_heading_sigma_rad = perturb_heading_sigma_rad;
  return s;
}

PlanFile plan_file(const CampaignPlan& plan) {
  PlanFile f;
  f.format = std::string(kPlanFormats[0]);
  f.plan_hash = plan.hash;
  f.hash_function = "FNV-1a 64 of the canonical plan text (docs/campaigns.md)";
  f.scenario_file = plan.scenario_file;
  f.scenario_fnv1a64 = hex64(common::fnv1a64(plan.scenario_text));
  f.mode = plan.spec.mode;
  f.base_seed = plan.spec.base_seed;
  f.seed_function = "seed(i) = splitmix64_mix(base_seed + (i + 1) * 0x9E3779B97F4A7C15) mod 2^64";
  f.runs_per_cell = plan.spec.runs_per_cell;
  f.perturb_pose_sigma_m = plan.spec.perturb_pose_sigma_m;
  f.perturb_heading_sigma_rad = plan.spec.perturb_heading_sigma_rad;
  f.axes = plan.spec.axes;
  f.cell_count = plan.cell_count;
  f.run_count = plan.run_count();
  for (std::size_t c = 0; c < plan.cell_count; ++c) {
    PlanCell cell{c, {}};
    const auto values = plan.cell_values(c);
    for (std::size_t a = 0; a < values.size(); ++a) cell.parameters[plan.spec.axes[a].key] = values[a];
    f.cells.push_back(std::move(cell));
  }
  // Every run (its seed is campaign_run_seed(base_seed, index) either way); left out of very large plans.
  for (std::size_t i = 0; i < plan.run_count() && plan.run_count() <= kMaxListedRuns; ++i)
    f.runs.push_back(plan.run(i));
  return f;
}

nlohmann::json plan_to_json(const CampaignPlan& plan) {
  return write_json_object(JsonTable<PlanFile>::get(), plan_file(plan));
}

PlanFile read_plan_file(const nlohmann::json& j, const std::string& source) {
  return read_json_object(JsonTable<PlanFile>::get(), j, JsonPlace{source, "", "a campaign plan"});
}

PlanFile read_plan_file(const std::filesystem::path& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(common::read_text_file(path));
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path.string() + " is not valid JSON: " + e.what());
  }
  return read_plan_file(j, path.string());
}

SweepSettings spec_from_json(const nlohmann::json& j) { return read_plan_file(j, "plan.json").spec(); }

std::vector<JsonKeyDoc> plan_key_docs() { return json_key_docs("`plan.json`", JsonTable<PlanFile>::get()); }

Shard parse_shard(std::string_view text) {
  const auto slash = text.find('/');
  const std::string t(text);
  if (slash == std::string_view::npos) {
    throw std::invalid_argument("--shard '" + t + "' is not of the form i/n (e.g. 0/4: the first of 4 shards)");
  }
  const auto i = parse_u64(text.substr(0, slash));
  const auto n = parse_u64(text.substr(slash + 1));
  if (!i || !n) throw std::invalid_argument("--shard '" + t + "': i and n must be non-negative integers (i/n)");
  if (*n < 1) throw std::invalid_argument("--shard '" + t + "': the shard count n must be at least 1");
  if (*i >= *n) {
    throw std::invalid_argument("--shard '" + t + "': the shard index counts from 0 and must be below n (0 to " +
                                std::to_string(*n - 1) + ")");
  }
  return Shard{static_cast<std::size_t>(*i), static_cast<std::size_t>(*n)};
}

std::optional<Shard> shard_from_slurm(const std::function<const char*(const char*)>& getenv) {
  const char* id_text = getenv("SLURM_ARRAY_TASK_ID");
  if (id_text == nullptr || *id_text == '\0') return std::nullopt;
  auto number = [&](const char* name, std::optional<std::uint64_t> fallback) -> std::uint64_t {
    const char* v = getenv(name);
    if (v == nullptr || *v == '\0') {
      if (fallback) return *fallback;
      throw std::invalid_argument(std::string("SLURM_ARRAY_TASK_ID is set but ") + name +
                                  " is not: cannot tell the shard count (pass --shard i/n)");
    }
    const auto parsed = parse_u64(v);
    if (!parsed) {
      throw std::invalid_argument(std::string(name) + "='" + v + "' is not a non-negative integer (pass --shard i/n)");
    }
    return *parsed;
  };
  const std::uint64_t id = number("SLURM_ARRAY_TASK_ID", std::nullopt);
  const std::uint64_t count = number("SLURM_ARRAY_TASK_COUNT", std::nullopt);
  const std::uint64_t min = number("SLURM_ARRAY_TASK_MIN", 0);
  const std::uint64_t step = number("SLURM_ARRAY_TASK_STEP", 1);
  const std::string where =
      "SLURM_ARRAY_TASK_ID=" + std::to_string(id) + ", SLURM_ARRAY_TASK_MIN=" + std::to_string(min) +
      ", SLURM_ARRAY_TASK_STEP=" + std::to_string(step) + ", SLURM_ARRAY_TASK_COUNT=" + std::to_string(count);
  if (count < 1) throw std::invalid_argument("SLURM_ARRAY_TASK_COUNT must be at least 1 (" + where + ")");
  if (step < 1) throw std::invalid_argument("SLURM_ARRAY_TASK_STEP must be at least 1 (" + where + ")");
  if (id < min || (id - min) % step != 0 || (id - min) / step >= count) {
    throw std::invalid_argument("the job array is not a contiguous range MIN-MAX[:STEP] (" + where +
                                "); submit it as --array=0-" + std::to_string(count - 1) + " or pass --shard i/n");
  }
  const char* max_text = getenv("SLURM_ARRAY_TASK_MAX");
  if (max_text != nullptr && *max_text != '\0') {
    const auto max = parse_u64(max_text);
    if (!max || *max < min || (*max - min) / step + 1 != count) {
      throw std::invalid_argument("the job array is not a contiguous range MIN-MAX[:STEP] (" + where +
                                  ", SLURM_ARRAY_TASK_MAX=" + max_text + "); submit it as --array=0-" +
                                  std::to_string(count - 1) + " or pass --shard i/n");
    }
  }
  return Shard{static_cast<std::size_t>((id - min) / step), static_cast<std::size_t>(count)};
}

std::vector<PoseOffset> pose_perturbation(std::uint64_t seed, std::size_t robots, double pose_sigma_m,
                                          double heading_sigma_rad) {
  common::GaussianStream rng(common::stream_seed(seed, "perturbation"));
  std::vector<PoseOffset> out(robots);
  for (auto& o : out) {
    o.dx_m = pose_sigma_m * rng.normal();
    o.dy_m = pose_sigma_m * rng.normal();
    o.dtheta_rad = heading_sigma_rad * rng.normal();
  }
  return out;
}

std::vector<worlds::ScenarioOverride> perturbation_overrides(const worlds::Scenario& scenario,
                                                             const std::vector<PoseOffset>& offsets,
                                                             double pose_sigma_m, double heading_sigma_rad) {
  std::vector<worlds::ScenarioOverride> out;
  for (std::size_t i = 0; i < scenario.robots.size() && i < offsets.size(); ++i) {
    const auto& p = scenario.robots[i].initial;
    const std::string prefix = "robots[" + std::to_string(i + 1) + "].";
    if (pose_sigma_m > 0) {
      out.push_back({prefix + "x_m", common::run_file_number(p.x_m + offsets[i].dx_m)});
      out.push_back({prefix + "y_m", common::run_file_number(p.y_m + offsets[i].dy_m)});
    }
    if (heading_sigma_rad > 0)
      out.push_back({prefix + "theta_rad", common::run_file_number(p.theta_rad + offsets[i].dtheta_rad)});
  }
  return out;
}

std::string run_dir_name(std::size_t index, std::size_t run_count) {
  std::size_t width = 6;
  for (std::size_t n = run_count > 0 ? run_count - 1 : 0, d = 1; n >= 10; n /= 10) {
    if (++d > width) width = d;
  }
  std::string s = std::to_string(index);
  if (s.size() < width) s.insert(0, width - s.size(), '0');
  return s;
}

}  // namespace hybridnav::engine
