#pragma once
// The merged campaign's files: campaign.csv (one row per run, no wall-clock columns: the same
// bytes however the campaign was run), timings.csv (wall times), cells.csv (per-cell statistics)
// and report.md. The plots are drawn by the cli/ glue (pictures/campaign_plots.hpp) from the
// series of campaign_statistics.hpp.

#include "engine/campaigns/campaign_statistics.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace hybridnav::engine {

/// One column of campaign.csv taken from the run summary: its name and its cell (empty for a
/// value that is null or absent, such as the physics columns of a kinematic run).
struct SummaryColumn {
  const char* name;
  std::string (*cell)(const RunSummary& summary);
};

/// The summary columns of campaign.csv (controller and the metrics), after run, cell, replicate,
/// the swept keys, seed, status, error and success.
const std::vector<SummaryColumn>& campaign_summary_columns();
/// Their names.
std::vector<std::string> campaign_metric_columns();

/// campaign.csv (one row per run, by index).
std::string campaign_csv(const CampaignData& data);
/// timings.csv: run, cell, status, sim_time_s, wall_time_s, real_time_factor.
std::string timings_csv(const CampaignData& data);
/// cells.csv: one row per cell with the statistics.
std::string cells_csv(const CampaignData& data, const std::vector<CellStatistics>& stats);

/// A figure referenced by report.md.
struct ReportFigure {
  std::string title;
  std::string file;  ///< relative to report.md
};
/// report.md: the campaign, an overview table, then a table per cell (quantiles, failure reasons).
std::string campaign_report(const CampaignData& data, const std::vector<CellStatistics>& stats,
                            const std::vector<ReportFigure>& figures);

/// Creates out for the merged outputs; refuses (std::runtime_error) a folder holding another
/// campaign's plan.json; writes plan.json and scenario.yaml there when it has none.
void prepare_merge_output(const CampaignData& data, const std::filesystem::path& out);

/// Writes campaign.csv, cells.csv, timings.csv and report.md into out (prepare_merge_output first).
/// figures are listed in the report.
void write_campaign_tables(const CampaignData& data, const std::filesystem::path& out,
                           const std::vector<ReportFigure>& figures);

}  // namespace hybridnav::engine
