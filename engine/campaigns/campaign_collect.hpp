#pragma once
// Collecting a campaign's runs from its folders (shards) for the merge (docs/campaigns.md): every
// planned run present exactly once, with the same plan hash.

#include "engine/campaigns/campaign_plan.hpp"
#include "engine/run_summary.hpp"

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace hybridnav::engine {

/// A refused merge: missing, duplicate or mismatched runs or shards. what() lists every problem.
class CampaignMergeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One finished run, as read back from its folder.
struct CampaignRunRecord {
  PlannedRun run;
  RunSummary summary;  ///< without the lists the tables do not use (jumps, clearances, laps, warnings)
  std::filesystem::path dir;
};

/// A whole campaign: its plan and every run, by index.
struct CampaignData {
  CampaignPlan plan;
  std::vector<CampaignRunRecord> runs;  ///< runs[i].run.index == i
};

/// Reads the folders (each with plan.json, scenario.yaml and runs/). Throws CampaignMergeError when
/// a folder is not a campaign, the plan hashes differ, a run belongs to another plan, or a planned
/// index is missing or present more than once (the message names the indices and folders).
CampaignData collect_campaign(const std::vector<std::filesystem::path>& dirs);

}  // namespace hybridnav::engine
