#pragma once
// The statistics of a collected campaign: per cell (report.md, cells.csv), the success-rate and
// distance plots' series, and the controllers side by side when controller.type is swept.

#include "engine/campaigns/campaign_collect.hpp"

#include <optional>
#include <string>
#include <vector>

namespace hybridnav::engine {

/// Runs grouped by cell, with the statistics of report.md and cells.csv.
struct Quantiles {
  std::size_t n{0};  ///< finite values
  double min{0}, p10{0}, median{0}, p90{0}, max{0};
};
struct CellStatistics {
  std::size_t cell{0};
  std::vector<std::string> values;  ///< of each axis
  std::size_t runs{0};
  std::size_t successes{0};
  double success_rate{0.0};
  double wilson_low{0.0}, wilson_high{0.0};  ///< 95 % Wilson score interval of the success rate
  std::size_t failed{0};                     ///< status "failed"
  std::size_t converged{0};
  std::size_t runs_with_collisions{0};  ///< collisions > 0
  std::size_t collisions{0};            ///< sum of collisions
  std::size_t runs_with_contacts{0};    ///< physics: robot-robot or robot-obstacle contacts > 0
  Quantiles min_pair_distance_m;        ///< over the runs that completed (status ok)
  Quantiles time_to_converge_s;         ///< over the runs that converged
  Quantiles final_target_distance_m;    ///< over the completed runs: the farthest robot's distance at the end (m)
  std::size_t v_verdict_runs{0};        ///< summaries from before the verdict in metres (converged meant V < tol)
  Quantiles saturation_fraction;        ///< physics: over the completed runs
  Quantiles mean_speed_mps;             ///< over the completed runs
  Quantiles final_V;                    ///< over the completed runs
  Quantiles patrol_rate_lpm;            ///< over the completed runs: |laps per minute|, mean over the robots
  std::vector<std::pair<std::string, std::size_t>> failure_reasons;  ///< error text, count (most frequent first)
};

/// min, 10 %, median, 90 %, max of the finite values.
Quantiles quantiles(std::vector<double> values);

std::vector<CellStatistics> cell_statistics(const CampaignData& data);

/// The axis the success-rate plot puts on x: x_key when given (must be swept; throws
/// std::invalid_argument otherwise), else the first swept noise.* key with several values, else the
/// first key with several values, else none (-1).
int success_plot_axis(const CampaignPlan& plan, const std::string& x_key);

/// Data of the success-rate plot: one series per combination of the other axes' values.
struct SuccessSeries {
  std::string name;       ///< "ground.wheel_friction=0.5" (empty for a single series)
  std::vector<double> x;  ///< the axis value (or its position 1, 2, ... when not a number)
  std::vector<double> rate;
  std::vector<double> low, high;  ///< the 95 % Wilson interval of each rate
};
struct SuccessPlotData {
  std::string x_label;
  std::vector<SuccessSeries> series;
  std::vector<std::string> x_value_labels;  ///< the axis values (for non-numeric axes)
  bool numeric_x{true};
};
SuccessPlotData success_plot_data(const CampaignData& data, const std::vector<CellStatistics>& stats, int axis);

/// Data of the minimum-distance plot: min_pair_distance_m of the completed runs of each cell.
struct CellSample {
  std::string label;  ///< short: the values of the axes that vary, or "cell N"
  std::vector<double> values;
};
std::vector<CellSample> min_distance_samples(const CampaignData& data);

/// The "Controllers side by side" comparison, when the campaign sweeps controller.type over several
/// values: one row per cell of the other axes, one group of statistics per controller.
struct ControllerGroup {
  std::size_t runs{0};
  std::size_t successes{0};
  std::size_t runs_with_contacts{0};    ///< physics: robot-robot or robot-obstacle contacts > 0
  std::size_t runs_with_collisions{0};  ///< barrier sign changes > 0
  Quantiles min_pair_distance_m;        ///< over the completed runs
  Quantiles time_to_converge_s;         ///< over the converged completed runs
  Quantiles saturation_fraction;        ///< physics: over the completed runs
  Quantiles mean_speed_mps;             ///< over the completed runs
  Quantiles patrol_rate_lpm;            ///< mean over robots of |laps_per_minute|, over the completed runs
};
struct ControllerComparisonRow {
  std::vector<std::string> values;      ///< of the other varying axes (other_axes order)
  std::string label;                    ///< "key=value, ..." ("all runs" without other axes)
  std::vector<ControllerGroup> groups;  ///< one per controller (controllers order)
};
struct ControllerComparison {
  std::size_t axis{0};                   ///< index of the controller.type axis
  std::vector<std::string> controllers;  ///< its values, in sweep order
  std::vector<std::size_t> other_axes;   ///< the other axes with several values
  std::vector<ControllerComparisonRow> rows;
};
/// The comparison, or nullopt when controller.type is not swept over several values.
std::optional<ControllerComparison> controller_comparison(const CampaignData& data);

/// One plot of the comparison: a metric against the other swept axis (or the row number of the
/// side-by-side table when several or none), one series per controller.
struct ControllerPlotData {
  std::string metric;    ///< "success rate", "min_pair_distance_m (median, m)", ...
  std::string file;      ///< controllers_<metric>.png
  bool fraction{false};  ///< the metric lies in [0, 1] (success rate, saturation fraction)
  std::string x_label;
  bool numeric_x{true};
  std::vector<std::string> x_value_labels;  ///< what x = 1, 2, ... stand for when !numeric_x
  struct Series {
    std::string name;  ///< the controller
    std::vector<double> x;
    std::vector<double> y;  ///< the metric (NaN where no run gives a value)
  };
  std::vector<Series> series;
};
/// The five plots (success rate, min pair distance, time to converge, saturation fraction, mean speed).
std::vector<ControllerPlotData> controller_plot_data(const CampaignData& data, const ControllerComparison& comparison);

}  // namespace hybridnav::engine
