#include "pictures/campaign_plots.hpp"

#include "common/file_output.hpp"
#include "common/image_limits.hpp"

#include "render/plot.hpp"
#include "render/png_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

namespace hybridnav::pictures {

namespace fs = std::filesystem;

namespace {

constexpr render::MarkerShape kMarkers[] = {render::MarkerShape::Circle, render::MarkerShape::Square,
                                            render::MarkerShape::Triangle, render::MarkerShape::Diamond,
                                            render::MarkerShape::Cross};

// Series i of n: its marker, and an x offset a few pixels from the others', so that equal values
// (e.g. rates of 1) stay visible side by side.
render::PlotSeries campaign_series(std::size_t i, std::size_t n, const std::string& name, const std::vector<double>& x,
                                   const std::vector<double>& y, double marker_size_px) {
  render::PlotSeries s;
  s.name = name;
  s.x = x;
  s.y = y;
  s.marker = kMarkers[i % std::size(kMarkers)];
  s.marker_size_px = marker_size_px;
  s.x_offset_px = (static_cast<double>(i) - 0.5 * (static_cast<double>(n) - 1.0)) * 7.0;
  return s;
}

render::LinePlot success_plot(const engine::CampaignData& data, const engine::SuccessPlotData& d) {
  render::LinePlot plot;
  plot.axes.title = "Success rate (" + std::to_string(data.plan.spec.runs_per_cell) + " runs per cell)";
  plot.axes.x_label = d.x_label;
  if (!d.numeric_x) {
    plot.axes.x_label += " (value number:";
    for (std::size_t i = 0; i < d.x_value_labels.size(); ++i) {
      plot.axes.x_label += (i ? ", " : " ") + std::to_string(i + 1) + " = " + d.x_value_labels[i];
    }
    plot.axes.x_label += ")";
  }
  plot.axes.y_label = "success rate";
  plot.axes.y_range = render::AxisRange{-0.05, 1.05};
  plot.axes.title += ", 95 % Wilson intervals";
  for (std::size_t i = 0; i < d.series.size(); ++i) {
    render::PlotSeries s = campaign_series(i, d.series.size(), d.series[i].name, d.series[i].x, d.series[i].rate, 9.0);
    s.y_low = d.series[i].low;
    s.y_high = d.series[i].high;
    plot.series.push_back(std::move(s));
  }
  if (d.series.size() <= 1) plot.axes.legend = render::LegendPlacement::None;
  return plot;
}

render::BoxPlot distance_plot(const engine::CampaignData& data, const std::vector<engine::CellSample>& samples) {
  render::BoxPlot plot;
  plot.axes.title = "Minimum pair distance per cell (completed runs)";
  std::string varying;
  for (const auto& a : data.plan.spec.axes) {
    if (a.values.size() > 1) varying += (varying.empty() ? "" : ", ") + a.key;
  }
  plot.axes.x_label =
      varying.empty() ? std::string("cell") : (data.plan.cell_count <= 8 ? varying : "cell (see report.md)");
  plot.axes.y_label = "min_pair_distance_m (m)";
  plot.axes.legend = render::LegendPlacement::None;
  for (const auto& s : samples) plot.groups.push_back({s.label, s.values, std::nullopt});
  return plot;
}

// A metric of the controllers' comparison against the other swept key, one series per controller.
render::LinePlot controller_plot(const engine::CampaignData& data, const engine::ControllerPlotData& d) {
  render::LinePlot plot;
  plot.axes.title =
      "Controllers: " + d.metric + " (" + std::to_string(data.plan.spec.runs_per_cell) + " runs per cell)";
  plot.axes.x_label = d.x_label;
  if (!d.numeric_x) {
    std::string values;
    for (std::size_t i = 0; i < d.x_value_labels.size(); ++i) {
      values += (i ? ", " : " ") + std::to_string(i + 1) + " = " + d.x_value_labels[i];
    }
    // Long lists (several other keys) stay in report.md's table, numbered by row.
    if (d.x_value_labels.size() > 1 && values.size() <= 90) plot.axes.x_label += " (" + values.substr(1) + ")";
  }
  plot.axes.y_label = d.metric;
  if (d.file == std::string("controllers_success_rate.png")) {
    plot.axes.y_range = render::AxisRange{-0.05, 1.05};
  } else if (d.fraction) {
    // From 0 to the largest value (at least 1 % and at most 1), so that small fractions stay visible.
    double top = 0.01;
    for (const auto& s : d.series) {
      for (double y : s.y) top = std::isfinite(y) ? std::max(top, y) : top;
    }
    top = std::min(top, 1.0);
    plot.axes.y_range = render::AxisRange{-0.05 * top, 1.05 * top};
  }
  if (!d.numeric_x && d.x_value_labels.size() == 1) plot.axes.x_range = render::AxisRange{0.5, 1.5};
  // Metrics spanning decades (time to converge, speeds of very different controllers) on a log axis.
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (const auto& s : d.series) {
    for (double y : s.y) {
      if (std::isfinite(y) && y > 0.0) {
        lo = std::min(lo, y);
        hi = std::max(hi, y);
      }
    }
  }
  if (!d.fraction && lo > 0.0 && hi / lo >= 100.0) plot.axes.y_scale = render::AxisScale::Log10;
  for (std::size_t i = 0; i < d.series.size(); ++i) {
    plot.series.push_back(campaign_series(i, d.series.size(), d.series[i].name, d.series[i].x, d.series[i].y, 10.0));
  }
  return plot;
}

}  // namespace

std::vector<engine::ReportFigure> write_campaign_plots(const engine::CampaignData& data,
                                                       const std::vector<engine::CellStatistics>& stats,
                                                       const fs::path& out, const CampaignPlotSettings& options) {
  const int axis = engine::success_plot_axis(data.plan, options.x_key);
  if (!options.enabled) return {};
  render::PlotRenderer renderer(options.size);
  const auto success = engine::success_plot_data(data, stats, axis);
  render::write_png((out / kSuccessPlotFile).string(), renderer.render(success_plot(data, success)));
  render::write_png((out / kMinDistancePlotFile).string(),
                    renderer.render(distance_plot(data, engine::min_distance_samples(data))));
  std::vector<engine::ReportFigure> figures = {{"Success rate against " + success.x_label, kSuccessPlotFile},
                                               {"Minimum pair distance per cell", kMinDistancePlotFile}};
  if (const auto cmp = engine::controller_comparison(data)) {
    for (const auto& d : engine::controller_plot_data(data, *cmp)) {
      render::write_png((out / d.file).string(), renderer.render(controller_plot(data, d)));
      figures.push_back({"Controllers side by side: " + d.metric + " against " + d.x_label, d.file});
    }
  }
  return figures;
}

engine::CampaignData merge_campaign(const std::vector<fs::path>& dirs, const fs::path& out,
                                    const CampaignPlotSettings& options) {
  engine::CampaignData data = engine::collect_campaign(dirs);
  (void)engine::success_plot_axis(data.plan, options.x_key);  // a bad --plot-x fails before anything is written
  engine::prepare_merge_output(data, out);
  const auto stats = engine::cell_statistics(data);
  std::vector<engine::ReportFigure> figures;
  std::string plot_error;
  std::exception_ptr write_error;
  try {
    figures = write_campaign_plots(data, stats, out, options);
  } catch (const common::OutputError&) {
    write_error = std::current_exception();  // the tables are still written, then the I/O error is told
  } catch (const std::runtime_error& e) {
    plot_error = e.what();  // the tables are still written
  }
  engine::write_campaign_tables(data, out, figures);
  if (write_error) std::rethrow_exception(write_error);
  if (!plot_error.empty()) {
    throw std::runtime_error("cannot draw the plots: " + plot_error +
                             " (campaign.csv, cells.csv, timings.csv and "
                             "report.md were written; --no-plots skips the plots)");
  }
  return data;
}

render::ImageSize parse_plot_size(std::string_view text) {
  const auto x = text.find('x');
  int w = 0, h = 0;
  const bool ok = x != std::string_view::npos &&
                  std::from_chars(text.data(), text.data() + x, w).ptr == text.data() + x &&
                  std::from_chars(text.data() + x + 1, text.data() + text.size(), h).ptr == text.data() + text.size();
  using namespace common;
  if (!ok || w < kMinPlotWidthPx || h < kMinPlotHeightPx || w > kMaxPlotSidePx || h > kMaxPlotSidePx) {
    const std::string max = std::to_string(kMaxPlotSidePx);
    throw std::invalid_argument("--plot-size '" + std::string(text) + "' must be WxH with " +
                                std::to_string(kMinPlotWidthPx) + " <= W <= " + max + " and " +
                                std::to_string(kMinPlotHeightPx) + " <= H <= " + max + " (px), e.g. 960x600");
  }
  return {w, h};
}

}  // namespace hybridnav::pictures
