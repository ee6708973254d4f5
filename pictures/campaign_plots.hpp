#pragma once
// cli/ glue between engine/campaigns/campaign_merge.hpp and render/plot.hpp: the PNG plots of a campaign
// (success rate against noise, distribution of the minimum pair distance per cell, the controllers
// side by side when controller.type is swept) and the whole
// merge step shared by `hybridnav merge` and the end of an unsharded `hybridnav sweep`.

#include "engine/campaigns/campaign_merge.hpp"
#include "render/image.hpp"

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace hybridnav::pictures {

/// How the plots are drawn.
struct CampaignPlotSettings {
  bool enabled{true};
  render::ImageSize size{960, 600};  ///< of each PNG (px)
  std::string x_key;                 ///< swept key on the success plot's x axis; empty: a noise.* key
};

/// The file names of the plots.
inline constexpr const char* kSuccessPlotFile = "success_rate.png";
inline constexpr const char* kMinDistancePlotFile = "min_distance.png";

/// Draws success_rate.png (one series per value of the other swept keys) and min_distance.png
/// (a box plot per cell) into out, and, when controller.type is swept, the controllers_*.png plots
/// of the side-by-side comparison (one series per controller); returns them as report figures. Throws
/// std::invalid_argument for a bad x_key and std::runtime_error when rendering or writing fails.
std::vector<engine::ReportFigure> write_campaign_plots(const engine::CampaignData& data,
                                                       const std::vector<engine::CellStatistics>& stats,
                                                       const std::filesystem::path& out,
                                                       const CampaignPlotSettings& options);

/// Checks and reads the folders (engine::collect_campaign), then writes campaign.csv, cells.csv,
/// timings.csv, report.md and the plots into out. Throws engine::CampaignMergeError for refused
/// folders, std::invalid_argument for bad options, std::runtime_error for write failures (when
/// only the plots fail, the tables are written before the error is thrown).
engine::CampaignData merge_campaign(const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& out,
                                    const CampaignPlotSettings& options);

/// Parses "WxH" (px); throws std::invalid_argument.
render::ImageSize parse_plot_size(std::string_view text);

}  // namespace hybridnav::pictures
