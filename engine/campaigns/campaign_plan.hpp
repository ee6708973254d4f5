#pragma once
// The plan of a robustness campaign (docs/campaigns.md): a grid (cartesian product) of scenario
// overrides, K seeds per cell, optional Gaussian perturbation of the initial poses. The plan is a
// pure function of the scenario text, the sweep spec and the base seed; its hash identifies the
// campaign, so that shards, resumed runs and merges can check that they belong together.

#include "common/random_streams.hpp"
#include "engine/run_summary.hpp"
#include "worlds/scenario.hpp"
#include "worlds/scenario_loader.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hybridnav::engine {

/// One swept scenario key and its values (YAML text, as the user wrote them).
struct SweepAxis {
  std::string key;                  ///< "noise.pose_sigma_m", "robots[2].x_m"
  std::vector<std::string> values;  ///< "0", "0.01", "[1, 2]"
};

/// Parses "KEY=V1,V2,..." into an axis. Commas inside [], {} or quotes do not split, so
/// "snapshots.times_s=[0, 1],[0, 2]" has two values. Throws std::invalid_argument.
SweepAxis parse_sweep_axis(std::string_view text);

/// What a campaign sweeps. Everything here (and the scenario text) goes into the plan hash.
struct SweepSettings {
  std::vector<SweepAxis> axes;   ///< the grid; the first axis varies slowest
  std::size_t runs_per_cell{1};  ///< K
  std::uint64_t base_seed{1};    ///< S
  RunMode mode{RunMode::Physics};
  double perturb_pose_sigma_m{0.0};       ///< sigma of the Gaussian added to each x_m and y_m
  double perturb_heading_sigma_rad{0.0};  ///< sigma of the Gaussian added to each theta_rad
};

/// One run of the plan: index = cell * K + replicate.
struct PlannedRun {
  std::size_t index{0};
  std::size_t cell{0};
  std::size_t replicate{0};
  std::uint64_t seed{0};  ///< campaign_run_seed(base_seed, index), applied as the override seed=<value>
};

/// The campaign's plan. Built by make_plan only.
struct CampaignPlan {
  std::string scenario_text;  ///< the scenario file's bytes
  std::string scenario_file;  ///< its file name without folders (used in messages)
  SweepSettings spec;
  std::size_t cell_count{1};
  std::string hash;  ///< 16 lowercase hex digits: FNV-1a 64 of canonical_text()

  std::size_t run_count() const { return cell_count * spec.runs_per_cell; }
  PlannedRun run(std::size_t index) const;
  /// The value index of each axis in a cell (the first axis varies slowest).
  std::vector<std::size_t> cell_coordinates(std::size_t cell) const;
  /// The value text of each axis in a cell.
  std::vector<std::string> cell_values(std::size_t cell) const;
  /// key=value for each axis of the cell.
  std::vector<worlds::ScenarioOverride> cell_overrides(std::size_t cell) const;
  /// The cell's overrides followed by seed=<the run's seed>.
  std::vector<worlds::ScenarioOverride> run_overrides(std::size_t index) const;
  /// The serialization the hash is taken of (documented in docs/campaigns.md).
  std::string canonical_text() const;
};

/// Checks the spec (no empty or duplicate axes, no "seed" axis, K >= 1, finite sigmas >= 0, at
/// most 10^9 runs) and builds the plan. Pure: equal inputs give equal plans and hashes. Throws
/// std::invalid_argument. Does not parse the scenario (see validate_plan_scenarios).
CampaignPlan make_plan(std::string scenario_text, std::string scenario_file, SweepSettings spec);

/// Loads the scenario with each axis value in turn (the other axes at their first value) and
/// throws worlds::ScenarioError (prefixed with the offending --set) for the first that fails.
void validate_plan_scenarios(const CampaignPlan& plan);

/// The seed of run `index`: the (index+1)-th output of SplitMix64 started at base_seed, i.e.
/// splitmix64_mix(base_seed + (index + 1) * 0x9E3779B97F4A7C15) (mod 2^64). Depends on nothing else.
std::uint64_t campaign_run_seed(std::uint64_t base_seed, std::uint64_t index);
/// 16 lowercase hex digits.
std::string hex64(std::uint64_t v);

/// One cell of plan.json: its index and the value text of each swept key.
struct PlanCell {
  std::size_t cell{0};
  std::map<std::string, std::string> parameters;  ///< key -> value text
};

/// plan.json as written and read, through its field table (campaign_plan.cpp; the key tables of
/// docs/campaigns.md, `hybridnav validate --plan-keys`).
struct PlanFile {
  std::string format;         ///< "hybridnav-campaign-plan/1"
  std::string plan_hash;      ///< CampaignPlan::hash
  std::string hash_function;  ///< how the hash is taken (text for the reader)
  std::string scenario_file;
  std::string scenario_fnv1a64;  ///< 16 hex digits of the scenario text's FNV-1a 64
  RunMode mode{RunMode::Physics};
  std::uint64_t base_seed{1};
  std::string seed_function;  ///< how the run seeds are derived (text for the reader)
  std::size_t runs_per_cell{1};
  double perturb_pose_sigma_m{0.0};
  double perturb_heading_sigma_rad{0.0};
  std::vector<SweepAxis> axes;
  std::size_t cell_count{1};
  std::size_t run_count{1};
  std::vector<PlanCell> cells;
  std::vector<PlannedRun> runs;  ///< every run; empty for plans of more than 100000 runs

  /// The sweep settings it holds.
  SweepSettings spec() const;
};

/// plan.json of a plan: the spec, the hash, the counts, and every run (index, cell, replicate, seed).
PlanFile plan_file(const CampaignPlan& plan);
/// plan_file(plan) written through the table.
nlohmann::json plan_to_json(const CampaignPlan& plan);
/// Reads plan.json strictly through the table (throws std::runtime_error "<source>: key: what is wrong").
PlanFile read_plan_file(const nlohmann::json& plan_json, const std::string& source);
/// Reads and checks a plan.json file.
PlanFile read_plan_file(const std::filesystem::path& path);
/// The spec stored in plan.json (read_plan_file(...).spec()).
SweepSettings spec_from_json(const nlohmann::json& plan_json);
/// plan.json's key tables (docs/campaigns.md).
std::vector<JsonKeyDoc> plan_key_docs();

/// Which runs a process executes: those with index % count == index.
struct Shard {
  std::size_t index{0};
  std::size_t count{1};
  bool contains(std::size_t run) const { return run % count == index; }
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
};

/// Parses "i/n" with 0 <= i < n. Throws std::invalid_argument with a clear message.
Shard parse_shard(std::string_view text);

/// The shard of a Slurm job array task: (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN) /
/// SLURM_ARRAY_TASK_STEP of SLURM_ARRAY_TASK_COUNT. nullopt when SLURM_ARRAY_TASK_ID is unset;
/// throws std::invalid_argument when the variables are malformed or the array is not contiguous.
/// getenv is a parameter so that tests can pass a fake environment.
std::optional<Shard> shard_from_slurm(const std::function<const char*(const char*)>& getenv);

/// Offsets added to one robot's initial pose.
struct PoseOffset {
  double dx_m{0.0};
  double dy_m{0.0};
  double dtheta_rad{0.0};
};

/// The perturbation of a run: three standard normals per robot (x, y, theta, robot by robot) from
/// the run's stream "perturbation" (GaussianStream(stream_seed(seed, "perturbation"))), scaled by
/// the sigmas. Independent of the platform's <random>.
std::vector<PoseOffset> pose_perturbation(std::uint64_t seed, std::size_t robots, double pose_sigma_m,
                                          double heading_sigma_rad);

/// Overrides robots[i].x_m / y_m / theta_rad = initial + offset (only for non-zero sigmas).
std::vector<worlds::ScenarioOverride> perturbation_overrides(const worlds::Scenario& scenario,
                                                             const std::vector<PoseOffset>& offsets,
                                                             double pose_sigma_m, double heading_sigma_rad);

/// The folder name of a run: its index with at least 6 digits ("000123").
std::string run_dir_name(std::size_t index, std::size_t run_count);

}  // namespace hybridnav::engine
