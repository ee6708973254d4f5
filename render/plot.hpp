#pragma once
// Simple, legible report plots drawn with the same GL machinery and fonts as the frames: line plots
// with markers, histograms and box plots, each with axes, numeric ticks, axis titles and a legend.
// Coordinates of data are in the caller's units; sizes marked _px are screen pixels.

#include "render/canvas.hpp"
#include "render/color.hpp"
#include "render/font_atlas.hpp"
#include "render/image.hpp"
#include "render/offscreen_painter.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace hybridnav::render {

/// The marker drawn at each data point of a series.
enum class MarkerShape { None, Circle, Square, Triangle, Diamond, Cross };

/// Where the legend box goes, inside the plot area; Best picks the corner hiding the least data.
enum class LegendPlacement { None, Best, TopRight, TopLeft, BottomRight, BottomLeft };

/// How an axis maps data to pixels: linear, or log10 (data > 0; ticks at powers of ten).
enum class AxisScale { Linear, Log10 };

/// An axis interval in data units (min < max).
struct AxisRange {
  double min{0.0};
  double max{1.0};
};

/// Titles, ranges and decorations shared by every plot kind.
struct PlotAxes {
  std::string title{};                 ///< above the plot; empty: none
  std::string x_label{};               ///< below the x axis, e.g. "lookahead distance (m)"
  std::string y_label{};               ///< left of the y axis, rotated
  std::optional<AxisRange> x_range{};  ///< unset: the data range plus 5 % (ignored by box plots)
  std::optional<AxisRange> y_range{};  ///< unset: the data range plus 5 % (histograms: 0 to max count)
  bool grid{true};                     ///< light grid lines at the ticks
  LegendPlacement legend{LegendPlacement::Best};
  AxisScale x_scale{AxisScale::Linear};  ///< Log10: values <= 0 are left out (break the line)
  AxisScale y_scale{AxisScale::Linear};
  /// Best only: when every corner of the plot area would cover data, put the legend right of it.
  bool legend_outside_if_covering{true};
};

/// One line-plot series: points (x[i], y[i]); a non-finite value breaks the line there.
struct PlotSeries {
  std::string name{};  ///< legend entry; empty: left out of the legend
  std::vector<double> x{};
  std::vector<double> y{};       ///< same length as x
  std::optional<Color> color{};  ///< unset: robot_color(series index)
  bool line{true};               ///< connect the points
  double line_width_px{2.0};     ///< (px)
  MarkerShape marker{MarkerShape::Circle};
  double marker_size_px{7.0};   ///< marker width (px)
  std::vector<double> y_low{};  ///< error bars from y_low[i] to y_high[i] (empty: none; same length as x)
  std::vector<double> y_high{};
  double x_offset_px{0.0};  ///< shifts the whole series sideways (px), so equal series stay apart
  double dash_px{0.0};      ///< dashed line (px); 0: solid
  double gap_px{0.0};
};

/// A horizontal (threshold) or vertical (event) line across the plot area, drawn under the data.
struct ReferenceLine {
  std::string name{};    ///< legend entry; lines sharing a name share one entry; empty: none
  bool vertical{false};  ///< true: x = value; false: y = value
  double value{0.0};     ///< data units
  Color color{Color::rgb8(120, 120, 120)};
  double width_px{1.5};
  double dash_px{6.0};  ///< 0: solid
  double gap_px{4.0};
};

/// Several series against shared axes.
struct LinePlot {
  PlotAxes axes{};
  std::vector<PlotSeries> series{};
  std::vector<ReferenceLine> references{};
};

/// Where a line plot's data lands: the plot area (px) and the axes' ranges and scales.
struct PlotLayout {
  PixelRect area{};    ///< inside the axis frame (px)
  AxisRange x{}, y{};  ///< data ranges shown
  AxisScale x_scale{AxisScale::Linear}, y_scale{AxisScale::Linear};
  bool legend_outside{false};  ///< the legend sits right of the area
  /// Pixel position of a data point (px).
  Vec2 to_pixel(double x, double y) const;
};

/// A sample of values (histogram series or box-plot group).
struct Distribution {
  std::string name{};            ///< legend entry (histogram) or category label (box plot)
  std::vector<double> values{};  ///< non-finite values are ignored
  std::optional<Color> color{};  ///< unset: robot_color(index)
};

/// Histograms of one or more samples over shared bins, drawn as translucent overlaid bars.
struct Histogram {
  PlotAxes axes{};  ///< an empty y_label reads "count"
  std::vector<Distribution> series{};
  int bins{20};  ///< equal-width bins over axes.x_range or the data range (1..1000)
};

/// Box plots, one per group: box from first to third quartile, median line, whiskers to the furthest
/// values within 1.5 IQR of the box, points beyond drawn as outliers.
struct BoxPlot {
  PlotAxes axes{};
  std::vector<Distribution> groups{};
};

/// Five-number summary used by box plots (data units).
struct BoxStatistics {
  std::size_t count{0};
  double q1{0.0};
  double median{0.0};
  double q3{0.0};
  double whisker_low{0.0};         ///< smallest value >= q1 - 1.5 IQR
  double whisker_high{0.0};        ///< largest value <= q3 + 1.5 IQR
  std::vector<double> outliers{};  ///< values beyond the whiskers, ascending
};

/// Quartiles (linear interpolation between order statistics), whiskers and outliers of the finite values.
BoxStatistics box_statistics(std::vector<double> values);

/// "Nice" tick positions (multiples of 1, 2 or 5 times a power of ten) inside [min, max], about target_count.
std::vector<double> nice_ticks(double min, double max, int target_count = 6);

/// Ticks of a log10 axis over [min, max] (min > 0): powers of ten (every 1, 2, 3... decades, about
/// target_count), or 1-2-5 steps when fewer than three powers of ten lie inside.
std::vector<double> log_ticks(double min, double max, int target_count = 6);

/// The labels of log_ticks, every decade written the same way: "10⁻³" when all are powers of ten,
/// plain decimals for 1-2-5 ticks within [1e-3, 1e4], else "5·10⁻³", "10⁻²", "2·10⁻²".
std::vector<std::string> log_tick_labels(const std::vector<double>& ticks);

/// A tick label for value with just enough decimals for tick spacing step ("0.25", "10", "1e-07").
std::string format_tick(double value, double step);

/// Font sizes and antialiasing of plots.
struct PlotStyle {
  double title_size_px{20.0};
  double axis_label_size_px{16.0};
  double tick_label_size_px{13.0};
  double legend_size_px{14.0};
  int msaa_samples{4};
  FontFiles fonts{};
};

/// Appends a line plot filling an image of `size` to `canvas` (px); pure geometry, no GL. Returns
/// where the data went.
PlotLayout draw_plot(Canvas& canvas, const LinePlot& plot, ImageSize size, const PlotStyle& style);
/// Appends a histogram filling an image of `size` to `canvas` (px).
void draw_plot(Canvas& canvas, const Histogram& plot, ImageSize size, const PlotStyle& style);
/// Appends box plots filling an image of `size` to `canvas` (px).
void draw_plot(Canvas& canvas, const BoxPlot& plot, ImageSize size, const PlotStyle& style);

/// Renders plots of one size (px, default 960x600) with its own GL context; not thread-safe.
class PlotRenderer {
 public:
  /// Throws std::invalid_argument for a bad size and std::runtime_error when GL or fonts fail.
  explicit PlotRenderer(ImageSize size = {960, 600}, PlotStyle style = {});
  ~PlotRenderer();
  PlotRenderer(const PlotRenderer&) = delete;
  PlotRenderer& operator=(const PlotRenderer&) = delete;

  /// The line plot as an image (RGBA8, rows top to bottom).
  Image render(const LinePlot& plot);
  /// The histogram as an image.
  Image render(const Histogram& plot);
  /// The box plots as an image.
  Image render(const BoxPlot& plot);

  /// Size of every rendered plot (px).
  ImageSize size() const { return size_; }

 private:
  template <class Plot>
  Image render_any(const Plot& plot);

  ImageSize size_{};
  PlotStyle style_;
  std::unique_ptr<OffscreenPainter> painter_;
};

}  // namespace hybridnav::render
