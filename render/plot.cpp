#include "render/plot.hpp"

#include "common/sample_quantile.hpp"
#include "render/palette.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace hybridnav::render {

namespace {

constexpr double tick_length_px = 5.0;
constexpr Color axis_color = Color::rgb8(20, 20, 20);
constexpr Color grid_color = Color::rgb8(228, 228, 228);

AxisRange checked(const AxisRange& r, const char* which) {
  if (!std::isfinite(r.min) || !std::isfinite(r.max) || !(r.max > r.min)) {
    throw std::invalid_argument(std::string("invalid plot ") + which + " range [" + std::to_string(r.min) + ", " +
                                std::to_string(r.max) + "]: need finite min < max");
  }
  return r;
}

// The finite data range padded by 5 % on both sides (a unit range around a single value).
AxisRange padded_range(double lo, double hi) {
  if (!(lo <= hi)) return {0.0, 1.0};
  if (hi - lo <= std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(lo))) {
    const double d = lo == 0.0 ? 1.0 : 0.1 * std::abs(lo);
    return {lo - d, hi + d};
  }
  const double pad = 0.05 * (hi - lo);
  return {lo - pad, hi + pad};
}

double forward(double v, AxisScale scale) {
  if (scale == AxisScale::Linear) return v;
  return v > 0.0 ? std::log10(v) : std::numeric_limits<double>::quiet_NaN();
}

// The positive finite data range padded by 5 % of its decades (one decade around a single value).
AxisRange padded_log_range(double lo, double hi) {
  if (!(lo <= hi) || !(lo > 0.0)) return {0.1, 10.0};
  const double a = std::log10(lo), b = std::log10(hi);
  if (b - a < 1e-12) return {std::pow(10.0, a - 0.5), std::pow(10.0, b + 0.5)};
  const double pad = 0.05 * (b - a);
  return {std::pow(10.0, a - pad), std::pow(10.0, b + pad)};
}

struct Axes2D {
  PixelRect area;
  AxisRange x;
  AxisRange y;
  AxisScale xs{AxisScale::Linear};
  AxisScale ys{AxisScale::Linear};
  std::vector<double> x_ticks;
  std::vector<std::string> x_tick_labels;
  std::vector<double> y_ticks;
  std::vector<std::string> y_tick_labels;
  std::vector<double> x_minor;  // log axes: 2..9 times the powers of ten
  std::vector<double> y_minor;

  double px(double value) const {
    const double a = forward(x.min, xs), b = forward(x.max, xs);
    return area.left + (forward(value, xs) - a) / (b - a) * area.width();
  }
  double py(double value) const {
    const double a = forward(y.min, ys), b = forward(y.max, ys);
    return area.bottom - (forward(value, ys) - a) / (b - a) * area.height();
  }
  Vec2 to_pixel(double vx, double vy) const { return {px(vx), py(vy)}; }
  // A point the axes can show (finite, positive on log axes).
  bool valid(double vx, double vy) const { return std::isfinite(forward(vx, xs)) && std::isfinite(forward(vy, ys)); }
};

std::vector<double> log_minor_ticks(const AxisRange& r) {
  std::vector<double> out;
  const double decades = std::log10(r.max) - std::log10(r.min);
  if (decades > 8.0) return out;
  for (double e = std::floor(std::log10(r.min)); e <= std::ceil(std::log10(r.max)); e += 1.0) {
    for (int m = 2; m <= 9; ++m) {
      const double v = m * std::pow(10.0, e);
      if (v >= r.min && v <= r.max) out.push_back(v);
    }
  }
  return out;
}

std::vector<std::string> tick_labels(const std::vector<double>& ticks) {
  const double step = ticks.size() >= 2 ? ticks[1] - ticks[0] : (ticks.empty() ? 1.0 : std::abs(ticks[0]));
  std::vector<std::string> labels;
  for (double t : ticks) labels.push_back(format_tick(t, step));
  return labels;
}

// Lays out the plot area and returns the mapping (draws nothing). `categories` replaces numeric x
// ticks (box plots); extra_right_px leaves room for a legend right of the area.
Axes2D compute_layout(Canvas& canvas, const PlotAxes& axes, const std::string& y_label, ImageSize size,
                      const PlotStyle& style, AxisRange xr, AxisRange yr, const std::vector<std::string>* categories,
                      double extra_right_px = 0.0) {
  Axes2D a;
  a.x = xr;
  a.y = yr;
  a.xs = categories != nullptr ? AxisScale::Linear : axes.x_scale;
  a.ys = axes.y_scale;
  if (a.ys == AxisScale::Log10) {
    a.y_ticks = log_ticks(yr.min, yr.max, 6);
    a.y_tick_labels = log_tick_labels(a.y_ticks);
    a.y_minor = log_minor_ticks(yr);
  } else {
    a.y_ticks = nice_ticks(yr.min, yr.max, 6);
    a.y_tick_labels = tick_labels(a.y_ticks);
  }
  if (categories != nullptr) {
    for (std::size_t i = 0; i < categories->size(); ++i) a.x_ticks.push_back(static_cast<double>(i + 1));
    a.x_tick_labels = *categories;
  } else if (a.xs == AxisScale::Log10) {
    a.x_ticks = log_ticks(xr.min, xr.max, 7);
    a.x_tick_labels = log_tick_labels(a.x_ticks);
    a.x_minor = log_minor_ticks(xr);
  } else {
    a.x_ticks = nice_ticks(xr.min, xr.max, 7);
    a.x_tick_labels = tick_labels(a.x_ticks);
  }
  double y_label_width = 0.0;
  for (const auto& label : a.y_tick_labels) {
    y_label_width = std::max(y_label_width, canvas.measure_text(label, style.tick_label_size_px).width_px);
  }
  const TextExtent tick_text = canvas.measure_text("0", style.tick_label_size_px);
  const TextExtent axis_text = canvas.measure_text("Ag", style.axis_label_size_px);
  const double top =
      axes.title.empty()
          ? 18.0
          : 14.0 + canvas.measure_text(axes.title, style.title_size_px, FontWeight::Bold).height_px + 10.0;
  const double left =
      12.0 + (y_label.empty() ? 0.0 : axis_text.height_px + 10.0) + y_label_width + 6.0 + tick_length_px;
  const double bottom =
      12.0 + (axes.x_label.empty() ? 0.0 : axis_text.height_px + 8.0) + tick_text.height_px + 4.0 + tick_length_px;
  const double right = 28.0 + extra_right_px;
  a.area = {std::round(left) + 0.5, std::round(top) + 0.5, std::round(size.width - right) + 0.5,
            std::round(size.height - bottom) + 0.5};
  if (a.area.width() < 20.0 || a.area.height() < 20.0) {
    throw std::invalid_argument("plot image " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                                " px is too small for its axes and labels");
  }
  return a;
}

// The light grid at the major ticks, under the data.
void draw_grid(Canvas& canvas, const Axes2D& a, const PlotAxes& axes, bool categories) {
  if (!axes.grid) return;
  const StrokeStyle grid{grid_color, 1.0, false, 0.0, 0.0};
  for (double t : a.y_ticks) {
    const Vec2 line[2] = {{a.area.left, std::round(a.py(t)) + 0.5}, {a.area.right, std::round(a.py(t)) + 0.5}};
    canvas.stroke_polyline(line, grid);
  }
  if (!categories) {
    for (double t : a.x_ticks) {
      const Vec2 line[2] = {{std::round(a.px(t)) + 0.5, a.area.top}, {std::round(a.px(t)) + 0.5, a.area.bottom}};
      canvas.stroke_polyline(line, grid);
    }
  }
}

Axes2D layout_axes(Canvas& canvas, const PlotAxes& axes, const std::string& y_label, ImageSize size,
                   const PlotStyle& style, AxisRange xr, AxisRange yr, const std::vector<std::string>* categories) {
  Axes2D a = compute_layout(canvas, axes, y_label, size, style, xr, yr, categories);
  draw_grid(canvas, a, axes, categories != nullptr);
  return a;
}

// Frame, ticks, tick labels and titles, drawn over the data.
void finish_axes(Canvas& canvas, const Axes2D& a, const PlotAxes& axes, ImageSize size, const PlotStyle& style,
                 const std::string& y_label) {
  canvas.stroke_rect(a.area, {axis_color, 1.2, true, 0.0, 0.0});
  TextStyle tick;
  tick.size_px = style.tick_label_size_px;
  tick.color = axis_color;
  const StrokeStyle tick_line{axis_color, 1.2, false, 0.0, 0.0};
  for (std::size_t i = 0; i < a.x_ticks.size(); ++i) {
    const double x = std::round(a.px(a.x_ticks[i])) + 0.5;
    const Vec2 line[2] = {{x, a.area.bottom}, {x, a.area.bottom + tick_length_px}};
    canvas.stroke_polyline(line, tick_line);
    tick.anchor = TextAnchor::Top;
    canvas.draw_text({x, a.area.bottom + tick_length_px + 3.0}, a.x_tick_labels[i], tick);
  }
  for (std::size_t i = 0; i < a.y_ticks.size(); ++i) {
    const double y = std::round(a.py(a.y_ticks[i])) + 0.5;
    const Vec2 line[2] = {{a.area.left - tick_length_px, y}, {a.area.left, y}};
    canvas.stroke_polyline(line, tick_line);
    tick.anchor = TextAnchor::Right;
    canvas.draw_text({a.area.left - tick_length_px - 4.0, y}, a.y_tick_labels[i], tick);
  }
  const StrokeStyle minor_line{axis_color, 1.0, false, 0.0, 0.0};
  for (double t : a.x_minor) {
    const double x = std::round(a.px(t)) + 0.5;
    const Vec2 line[2] = {{x, a.area.bottom}, {x, a.area.bottom + 0.6 * tick_length_px}};
    canvas.stroke_polyline(line, minor_line);
  }
  for (double t : a.y_minor) {
    const double y = std::round(a.py(t)) + 0.5;
    const Vec2 line[2] = {{a.area.left - 0.6 * tick_length_px, y}, {a.area.left, y}};
    canvas.stroke_polyline(line, minor_line);
  }
  TextStyle label;
  label.size_px = style.axis_label_size_px;
  label.color = axis_color;
  if (!axes.x_label.empty()) {
    label.anchor = TextAnchor::Bottom;
    canvas.draw_text({0.5 * (a.area.left + a.area.right), size.height - 10.0}, axes.x_label, label);
  }
  if (!y_label.empty()) {
    label.anchor = TextAnchor::Top;
    label.vertical = true;
    canvas.draw_text({10.0, 0.5 * (a.area.top + a.area.bottom)}, y_label, label);
  }
  if (!axes.title.empty()) {
    TextStyle title;
    title.size_px = style.title_size_px;
    title.weight = FontWeight::Bold;
    title.color = axis_color;
    title.anchor = TextAnchor::Top;
    canvas.draw_text({0.5 * (a.area.left + a.area.right), 12.0}, axes.title, title);
  }
}

void draw_marker(Canvas& canvas, Vec2 c, MarkerShape shape, double size_px, Color color) {
  const double h = 0.5 * size_px;
  switch (shape) {
    case MarkerShape::None:
      break;
    case MarkerShape::Circle:
      canvas.fill_circle(c, h, color);
      break;
    case MarkerShape::Square:
      canvas.fill_rect({c.x - 0.9 * h, c.y - 0.9 * h, c.x + 0.9 * h, c.y + 0.9 * h}, color);
      break;
    case MarkerShape::Triangle: {
      const Vec2 t[3] = {{c.x, c.y - 1.15 * h}, {c.x + 1.0 * h, c.y + 0.75 * h}, {c.x - 1.0 * h, c.y + 0.75 * h}};
      canvas.fill_convex(t, color);
      break;
    }
    case MarkerShape::Diamond: {
      const Vec2 d[4] = {{c.x, c.y - 1.2 * h}, {c.x + h, c.y}, {c.x, c.y + 1.2 * h}, {c.x - h, c.y}};
      canvas.fill_convex(d, color);
      break;
    }
    case MarkerShape::Cross: {
      const double w = std::max(1.5, size_px / 4.0);
      const Vec2 d1[2] = {{c.x - h, c.y - h}, {c.x + h, c.y + h}};
      const Vec2 d2[2] = {{c.x - h, c.y + h}, {c.x + h, c.y - h}};
      canvas.stroke_polyline(d1, {color, w, false, 0.0, 0.0});
      canvas.stroke_polyline(d2, {color, w, false, 0.0, 0.0});
      break;
    }
  }
}

struct LegendEntry {
  std::string name;
  Color color;
  bool line{false};
  double line_width_px{2.0};
  MarkerShape marker{MarkerShape::None};
  double marker_size_px{7.0};
  bool patch{false};  // a filled square (histogram bars)
  double dash_px{0.0};
  double gap_px{0.0};
};

constexpr double legend_sample_w = 28.0;
constexpr double legend_pad = 8.0;

Vec2 legend_extent(Canvas& canvas, const std::vector<LegendEntry>& entries, const PlotStyle& style) {
  const double row_h = std::round(style.legend_size_px * 1.45);
  double text_w = 0.0;
  for (const auto& e : entries) text_w = std::max(text_w, canvas.measure_text(e.name, style.legend_size_px).width_px);
  return {std::round(legend_pad + legend_sample_w + 8.0 + text_w + legend_pad),
          std::round(legend_pad + row_h * static_cast<double>(entries.size()) + legend_pad * 0.5)};
}

PixelRect legend_corner_box(const Axes2D& a, LegendPlacement p, Vec2 extent) {
  const bool right = p == LegendPlacement::TopRight || p == LegendPlacement::BottomRight;
  const bool top = p == LegendPlacement::TopRight || p == LegendPlacement::TopLeft;
  const double x = right ? a.area.right - 10.0 - extent.x : a.area.left + 10.0;
  const double y = top ? a.area.top + 10.0 : a.area.bottom - 10.0 - extent.y;
  return PixelRect{x, y, x + extent.x, y + extent.y};
}

// The corner covering the fewest data samples (ties: top right, top left, bottom right, bottom
// left) and how many it covers.
std::pair<LegendPlacement, std::size_t> best_corner(const Axes2D& a, Vec2 extent, const std::vector<Vec2>& data_px) {
  std::size_t best_count = std::numeric_limits<std::size_t>::max();
  LegendPlacement placement = LegendPlacement::TopRight;
  for (LegendPlacement p : {LegendPlacement::TopRight, LegendPlacement::TopLeft, LegendPlacement::BottomRight,
                            LegendPlacement::BottomLeft}) {
    const PixelRect r = legend_corner_box(a, p, extent).inflated(4.0);
    const auto count = static_cast<std::size_t>(
        std::count_if(data_px.begin(), data_px.end(), [&](const Vec2& q) { return r.contains(q.x, q.y); }));
    if (count < best_count) {
      best_count = count;
      placement = p;
    }
  }
  return {placement, best_count};
}

// Draws the legend box at `chosen` (its top-left corner matters; px).
void draw_legend_box(Canvas& canvas, const PixelRect& chosen, const std::vector<LegendEntry>& entries,
                     const PlotStyle& style) {
  const double row_h = std::round(style.legend_size_px * 1.45);
  const double x0 = chosen.left;
  const double y0 = chosen.top;
  const PixelRect box{std::round(x0) + 0.5, std::round(y0) + 0.5, std::round(x0 + chosen.width()) + 0.5,
                      std::round(y0 + chosen.height()) + 0.5};
  canvas.fill_rect(box, colors::white.with_alpha(0.92F));
  canvas.stroke_rect(box, {Color::rgb8(160, 160, 160), 1.0, true, 0.0, 0.0});
  TextStyle text;
  text.size_px = style.legend_size_px;
  text.color = axis_color;
  text.anchor = TextAnchor::Left;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const double cy = box.top + legend_pad + row_h * (static_cast<double>(i) + 0.5);
    const double sx = box.left + legend_pad;
    if (e.patch) {
      canvas.fill_rect({sx + 6.0, cy - 6.0, sx + legend_sample_w - 6.0, cy + 6.0}, e.color.with_alpha(0.5F));
      canvas.stroke_rect({sx + 6.0, cy - 6.0, sx + legend_sample_w - 6.0, cy + 6.0}, {e.color, 1.2, true, 0.0, 0.0});
    }
    if (e.line) {
      const Vec2 line[2] = {{sx, cy}, {sx + legend_sample_w, cy}};
      canvas.stroke_polyline(line, {e.color, e.line_width_px, false, e.dash_px, e.gap_px});
    }
    draw_marker(canvas, {sx + 0.5 * legend_sample_w, cy}, e.marker, e.marker_size_px, e.color);
    canvas.draw_text({sx + legend_sample_w + 8.0, cy}, e.name, text);
  }
}

void draw_legend(Canvas& canvas, const Axes2D& a, LegendPlacement placement, const std::vector<LegendEntry>& entries,
                 const PlotStyle& style, const std::vector<Vec2>& data_px) {
  if (placement == LegendPlacement::None || entries.empty()) return;
  const Vec2 extent = legend_extent(canvas, entries, style);
  if (placement == LegendPlacement::Best) placement = best_corner(a, extent, data_px).first;
  draw_legend_box(canvas, legend_corner_box(a, placement, extent), entries, style);
}

// Liang-Barsky: clips segment ab to rect; false when nothing is left.
bool clip_segment(Vec2& a, Vec2& b, const PixelRect& r) {
  double t0 = 0.0;
  double t1 = 1.0;
  const Vec2 d = b - a;
  const double p[4] = {-d.x, d.x, -d.y, d.y};
  const double q[4] = {a.x - r.left, r.right - a.x, a.y - r.top, r.bottom - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
    } else {
      const double t = q[i] / p[i];
      if (p[i] < 0.0) {
        t0 = std::max(t0, t);
      } else {
        t1 = std::min(t1, t);
      }
    }
  }
  if (t0 > t1) return false;
  const Vec2 a0 = a;
  a = a0 + d * t0;
  b = a0 + d * t1;
  return true;
}

void collect_range(const std::vector<double>& values, double& lo, double& hi) {
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
}

}  // namespace

// "10⁻³" for the power of ten 10^e.
static std::string power_of_ten_text(long e) {
  if (e == 0) return "1";
  if (e == 1) return "10";
  static const char* const digits[] = {"\u2070", "\u00b9", "\u00b2", "\u00b3", "\u2074",
                                       "\u2075", "\u2076", "\u2077", "\u2078", "\u2079"};
  std::string text = "10";
  if (e < 0) text += "\u207b";
  for (char ch : std::to_string(std::labs(e))) text += digits[ch - '0'];
  return text;
}

// The labels of a log axis, every decade written the same way: all powers of ten as "10⁻³";
// 1-2-5 ticks between 1e-3 and 1e4 as plain decimals (0.005, 0.01, 0.02); other 1-2-5 ticks as
// "5·10⁻³", "10⁻²", "2·10⁻²".
std::vector<std::string> log_tick_labels(const std::vector<double>& ticks) {
  std::vector<std::string> labels;
  bool powers = true, plain = true;
  for (double v : ticks) {
    const double e = std::floor(std::log10(v) + 1e-9);
    powers = powers && std::abs(v / std::pow(10.0, e) - 1.0) < 1e-9;
    plain = plain && v >= 1e-3 * (1 - 1e-12) && v <= 1e4 * (1 + 1e-12);
  }
  for (double v : ticks) {
    const double e = std::floor(std::log10(v) + 1e-9);
    const double m = std::round(v / std::pow(10.0, e) * 1e6) / 1e6;
    char buffer[32];
    if (powers) {
      labels.push_back(power_of_ten_text(static_cast<long>(e)));
    } else if (plain) {
      std::snprintf(buffer, sizeof buffer, "%g", v);
      labels.emplace_back(buffer);
    } else if (m == 1.0) {
      labels.push_back(power_of_ten_text(static_cast<long>(e)));
    } else {
      std::snprintf(buffer, sizeof buffer, "%g\u00b7", m);
      labels.push_back(buffer + power_of_ten_text(static_cast<long>(e)));
    }
  }
  return labels;
}

std::vector<double> nice_ticks(double min, double max, int target_count) {
  std::vector<double> ticks;
  if (!std::isfinite(min) || !std::isfinite(max) || !(max > min)) return ticks;
  const double raw = (max - min) / std::max(1, target_count);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / magnitude;
  const double step = (norm < 1.5 ? 1.0 : norm < 3.0 ? 2.0 : norm < 7.0 ? 5.0 : 10.0) * magnitude;
  const double first = std::ceil(min / step - 1e-9);
  for (double k = first; k * step <= max + step * 1e-9 && ticks.size() < 100; k += 1.0) {
    const double t = k * step;
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  }
  return ticks;
}

std::vector<double> log_ticks(double min, double max, int target_count) {
  std::vector<double> ticks;
  if (!std::isfinite(min) || !std::isfinite(max) || !(min > 0.0) || !(max > min)) return ticks;
  const double a = std::log10(min), b = std::log10(max);
  const double lo = std::ceil(a - 1e-9), hi = std::floor(b + 1e-9);
  if (hi - lo >= 2.0) {  // at least three powers of ten: every step-th decade
    const double step = std::max(1.0, std::ceil((hi - lo + 1.0) / std::max(1, target_count + 1)));
    for (double e = std::ceil(lo / step) * step; e <= hi + 1e-9 && ticks.size() < 100; e += step) {
      ticks.push_back(std::pow(10.0, e));
    }
    if (ticks.size() >= 3) return ticks;
    ticks.clear();
  }
  // Fewer than three powers of ten inside: 1, 2, 5 times powers of ten, or plain nice ticks.
  for (double e = std::floor(a); e <= std::ceil(b); e += 1.0) {
    for (double m : {1.0, 2.0, 5.0}) {
      const double v = m * std::pow(10.0, e);
      if (v >= min * (1 - 1e-12) && v <= max * (1 + 1e-12)) ticks.push_back(v);
    }
  }
  if (ticks.size() >= 3) return ticks;
  return nice_ticks(min, max, target_count);
}

std::string format_tick(double value, double step) {
  char buffer[64];
  if (value == 0.0) return "0";
  const double magnitude = std::max(std::abs(value), std::abs(step));
  if (magnitude >= 1e6 || std::abs(step) < 1e-5) {
    std::snprintf(buffer, sizeof buffer, "%g", value);
    return buffer;
  }
  const int decimals = std::clamp(static_cast<int>(-std::floor(std::log10(std::abs(step)) + 1e-9)), 0, 8);
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  std::string text = buffer;
  if (text.find_first_not_of("-0.") == std::string::npos) return "0";  // "-0.0" and friends
  return text;
}

BoxStatistics box_statistics(std::vector<double> values) {
  values = common::sorted_finite(std::move(values));
  BoxStatistics s;
  s.count = values.size();
  if (values.empty()) return s;
  s.q1 = common::quantile_sorted(values, 0.25);
  s.median = common::quantile_sorted(values, 0.5);
  s.q3 = common::quantile_sorted(values, 0.75);
  const double iqr = s.q3 - s.q1;
  const double lo_fence = s.q1 - 1.5 * iqr;
  const double hi_fence = s.q3 + 1.5 * iqr;
  s.whisker_low = s.q1;
  s.whisker_high = s.q3;
  for (double v : values) {
    if (v < lo_fence || v > hi_fence) {
      s.outliers.push_back(v);
    } else {
      s.whisker_low = std::min(s.whisker_low, v);
      s.whisker_high = std::max(s.whisker_high, v);
    }
  }
  return s;
}

Vec2 PlotLayout::to_pixel(double vx, double vy) const {
  Axes2D a;
  a.area = area;
  a.x = x;
  a.y = y;
  a.xs = x_scale;
  a.ys = y_scale;
  return a.to_pixel(vx, vy);
}

PlotLayout draw_plot(Canvas& canvas, const LinePlot& plot, ImageSize size, const PlotStyle& style) {
  validate_image_size(size);
  const AxisScale xs = plot.axes.x_scale;
  const AxisScale ys = plot.axes.y_scale;
  double x_lo = std::numeric_limits<double>::infinity();
  double x_hi = -x_lo;
  double y_lo = x_lo;
  double y_hi = -x_lo;
  auto take_y = [&](double y) {
    if (!std::isfinite(forward(y, ys))) return;
    y_lo = std::min(y_lo, y);
    y_hi = std::max(y_hi, y);
  };
  for (const PlotSeries& s : plot.series) {
    if (s.x.size() != s.y.size()) {
      throw std::invalid_argument("plot series '" + s.name + "' has " + std::to_string(s.x.size()) + " x values but " +
                                  std::to_string(s.y.size()) + " y values");
    }
    if ((!s.y_low.empty() || !s.y_high.empty()) && (s.y_low.size() != s.x.size() || s.y_high.size() != s.x.size())) {
      throw std::invalid_argument("plot series '" + s.name +
                                  "': error bars need as many y_low and y_high values as x values");
    }
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(forward(s.x[i], xs)) || !std::isfinite(forward(s.y[i], ys))) continue;
      x_lo = std::min(x_lo, s.x[i]);
      x_hi = std::max(x_hi, s.x[i]);
      take_y(s.y[i]);
      if (!s.y_low.empty()) {
        take_y(s.y_low[i]);
        take_y(s.y_high[i]);
      }
    }
  }
  for (const ReferenceLine& r : plot.references) {
    if (!r.vertical) take_y(r.value);
  }
  const auto range = [](AxisScale scale, double lo, double hi) {
    return scale == AxisScale::Log10 ? padded_log_range(lo, hi) : padded_range(lo, hi);
  };
  const AxisRange xr = plot.axes.x_range ? checked(*plot.axes.x_range, "x") : range(xs, x_lo, x_hi);
  const AxisRange yr = plot.axes.y_range ? checked(*plot.axes.y_range, "y") : range(ys, y_lo, y_hi);
  if ((xs == AxisScale::Log10 && !(xr.min > 0.0)) || (ys == AxisScale::Log10 && !(yr.min > 0.0))) {
    throw std::invalid_argument("a log axis needs a positive range");
  }

  // Legend entries: series, then named reference lines (one entry per name).
  std::vector<LegendEntry> legend;
  std::vector<Color> colors_of;
  for (std::size_t si = 0; si < plot.series.size(); ++si) {
    const PlotSeries& s = plot.series[si];
    colors_of.push_back(s.color.value_or(robot_color(si)));
    if (!s.name.empty()) {
      legend.push_back(
          {s.name, colors_of.back(), s.line, s.line_width_px, s.marker, s.marker_size_px, false, s.dash_px, s.gap_px});
    }
  }
  for (const ReferenceLine& r : plot.references) {
    if (r.name.empty()) continue;
    if (std::any_of(legend.begin(), legend.end(), [&](const LegendEntry& e) { return e.name == r.name; })) continue;
    legend.push_back({r.name, r.color, true, r.width_px, MarkerShape::None, 0.0, false, r.dash_px, r.gap_px});
  }

  // Points along the drawn data (px) for a layout, for the legend's placement.
  const auto data_samples = [&](const Axes2D& a) {
    std::vector<Vec2> samples;
    for (const PlotSeries& s : plot.series) {
      Vec2 prev{};
      bool have_prev = false;
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (!a.valid(s.x[i], s.y[i])) {
          have_prev = false;
          continue;
        }
        Vec2 p = a.to_pixel(s.x[i], s.y[i]);
        p.x += s.x_offset_px;
        if (s.line && have_prev) {
          Vec2 p0 = prev, p1 = p;
          if (clip_segment(p0, p1, a.area)) {
            const int steps = std::clamp(static_cast<int>(length(p1 - p0) / 4.0), 1, 400);
            for (int k = 0; k <= steps; ++k) samples.push_back(p0 + (p1 - p0) * (static_cast<double>(k) / steps));
          }
        } else if (a.area.contains(p.x, p.y)) {
          samples.push_back(p);
        }
        if (!s.y_low.empty() && a.valid(s.x[i], s.y_low[i]) && a.valid(s.x[i], s.y_high[i])) {
          const double y0 = a.py(s.y_low[i]), y1 = a.py(s.y_high[i]);
          for (double y = std::min(y0, y1); y <= std::max(y0, y1); y += 4.0) samples.push_back({p.x, y});
        }
        prev = p;
        have_prev = true;
      }
    }
    // Horizontal reference lines (limits, thresholds) are data the legend must not hide either.
    for (const ReferenceLine& r : plot.references) {
      if (r.vertical || !std::isfinite(forward(r.value, ys))) continue;
      const double y = a.py(r.value);
      if (y < a.area.top || y > a.area.bottom) continue;
      for (double x = a.area.left; x <= a.area.right; x += 4.0) samples.push_back({x, y});
    }
    return samples;
  };

  Axes2D a = compute_layout(canvas, plot.axes, plot.axes.y_label, size, style, xr, yr, nullptr);
  LegendPlacement placement = legend.empty() ? LegendPlacement::None : plot.axes.legend;
  bool outside = false;
  const Vec2 extent = legend.empty() ? Vec2{} : legend_extent(canvas, legend, style);
  if (placement == LegendPlacement::Best) {
    const auto [corner, covered] = best_corner(a, extent, data_samples(a));
    placement = corner;
    // Every corner hides data: move the legend right of the plot area, if the image is wide enough.
    if (covered > 0 && plot.axes.legend_outside_if_covering && size.width - extent.x - 20.0 > 0.55 * size.width) {
      outside = true;
      a = compute_layout(canvas, plot.axes, plot.axes.y_label, size, style, xr, yr, nullptr, extent.x + 4.0);
    }
  }
  draw_grid(canvas, a, plot.axes, false);

  // Reference lines under the data.
  for (const ReferenceLine& r : plot.references) {
    const double v = forward(r.value, r.vertical ? xs : ys);
    if (!std::isfinite(v)) continue;
    Vec2 p0 = r.vertical ? Vec2{a.px(r.value), a.area.top} : Vec2{a.area.left, a.py(r.value)};
    Vec2 p1 = r.vertical ? Vec2{a.px(r.value), a.area.bottom} : Vec2{a.area.right, a.py(r.value)};
    if (!a.area.inflated(0.01).contains(p0.x, p0.y) && !a.area.inflated(0.01).contains(p1.x, p1.y)) continue;
    const Vec2 line[2] = {p0, p1};
    canvas.stroke_polyline(line, {r.color, r.width_px, false, r.dash_px, r.gap_px});
  }

  for (std::size_t si = 0; si < plot.series.size(); ++si) {
    const PlotSeries& s = plot.series[si];
    const Color color = colors_of[si];
    const auto pixel = [&](std::size_t i) {
      Vec2 p = a.to_pixel(s.x[i], s.y[i]);
      p.x += s.x_offset_px;
      return p;
    };
    // Error bars: a vertical line with caps, under the line and markers.
    if (!s.y_low.empty()) {
      const double cap = 0.5 * std::max(6.0, s.marker_size_px);
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (!a.valid(s.x[i], s.y_low[i]) || !a.valid(s.x[i], s.y_high[i])) continue;
        const double x = a.px(s.x[i]) + s.x_offset_px;
        if (x < a.area.left || x > a.area.right) continue;
        const double y0 = std::clamp(a.py(s.y_low[i]), a.area.top, a.area.bottom);
        const double y1 = std::clamp(a.py(s.y_high[i]), a.area.top, a.area.bottom);
        const Vec2 bar[2] = {{x, y0}, {x, y1}};
        canvas.stroke_polyline(bar, {color, 1.5, false, 0.0, 0.0});
        for (double y : {y0, y1}) {
          const Vec2 c[2] = {{x - cap, y}, {x + cap, y}};
          canvas.stroke_polyline(c, {color, 1.5, false, 0.0, 0.0});
        }
      }
    }
    if (s.line) {
      std::vector<Vec2> piece;
      auto flush = [&] {
        if (piece.size() >= 2) canvas.stroke_polyline(piece, {color, s.line_width_px, false, s.dash_px, s.gap_px});
        piece.clear();
      };
      for (std::size_t i = 0; i + 1 < s.x.size(); ++i) {
        if (!a.valid(s.x[i], s.y[i]) || !a.valid(s.x[i + 1], s.y[i + 1])) {
          flush();
          continue;
        }
        Vec2 p0 = pixel(i);
        Vec2 p1 = pixel(i + 1);
        if (!clip_segment(p0, p1, a.area)) {
          flush();
          continue;
        }
        if (!piece.empty() && length(piece.back() - p0) > 1e-6) flush();
        if (piece.empty()) piece.push_back(p0);
        // Long runs of points closer than a third of a pixel are merged (400 s runs at 0.1 s).
        if (piece.size() >= 2 && length(p1 - piece[piece.size() - 2]) < 0.35) {
          piece.back() = p1;
        } else {
          piece.push_back(p1);
        }
      }
      flush();
    }
    if (s.marker != MarkerShape::None) {
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (!a.valid(s.x[i], s.y[i])) continue;
        const Vec2 p = pixel(i);
        if (a.area.contains(p.x, p.y)) draw_marker(canvas, p, s.marker, s.marker_size_px, color);
      }
    }
  }
  finish_axes(canvas, a, plot.axes, size, style, plot.axes.y_label);
  if (placement != LegendPlacement::None && !legend.empty()) {
    if (outside) {
      const double x = a.area.right + 12.0;
      draw_legend_box(canvas, {x, a.area.top, x + extent.x, a.area.top + extent.y}, legend, style);
    } else {
      draw_legend_box(canvas, legend_corner_box(a, placement, extent), legend, style);
    }
  }
  return PlotLayout{a.area, a.x, a.y, a.xs, a.ys, outside};
}

void draw_plot(Canvas& canvas, const Histogram& plot, ImageSize size, const PlotStyle& style) {
  validate_image_size(size);
  if (plot.bins < 1 || plot.bins > 1000) {
    throw std::invalid_argument("invalid histogram bin count " + std::to_string(plot.bins) + ": must be 1..1000");
  }
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const Distribution& d : plot.series) collect_range(d.values, lo, hi);
  AxisRange xr;
  if (plot.axes.x_range) {
    xr = checked(*plot.axes.x_range, "x");
  } else if (lo < hi) {
    xr = {lo, hi};
  } else {
    xr = lo <= hi ? AxisRange{lo - 0.5, hi + 0.5} : AxisRange{0.0, 1.0};
  }
  const double bin_w = (xr.max - xr.min) / plot.bins;
  std::vector<std::vector<double>> counts;
  double max_count = 0.0;
  for (const Distribution& d : plot.series) {
    std::vector<double> c(static_cast<std::size_t>(plot.bins), 0.0);
    for (double v : d.values) {
      if (!std::isfinite(v) || v < xr.min || v > xr.max) continue;
      const auto bin = std::min(static_cast<std::size_t>((v - xr.min) / bin_w), c.size() - 1);
      c[bin] += 1.0;
    }
    for (double n : c) max_count = std::max(max_count, n);
    counts.push_back(std::move(c));
  }
  const AxisRange yr =
      plot.axes.y_range ? checked(*plot.axes.y_range, "y") : AxisRange{0.0, std::max(1.0, max_count * 1.08)};
  const std::string y_label = plot.axes.y_label.empty() ? std::string("count") : plot.axes.y_label;
  const Axes2D a = layout_axes(canvas, plot.axes, y_label, size, style, xr, yr, nullptr);
  std::vector<LegendEntry> legend;
  std::vector<Vec2> samples;
  for (std::size_t si = 0; si < plot.series.size(); ++si) {
    const Color color = plot.series[si].color.value_or(robot_color(si));
    const float alpha = plot.series.size() > 1 ? 0.45F : 0.7F;
    for (std::size_t b = 0; b < counts[si].size(); ++b) {
      if (counts[si][b] <= 0.0) continue;
      const double x0 = a.px(xr.min + bin_w * static_cast<double>(b));
      const double x1 = a.px(xr.min + bin_w * static_cast<double>(b + 1));
      const double y1 = std::max(a.area.top, a.py(counts[si][b]));
      const PixelRect bar{x0, y1, x1, a.area.bottom};
      canvas.fill_rect(bar, color.with_alpha(alpha));
      canvas.stroke_rect(bar, {color, 1.0, true, 0.0, 0.0});
      for (double sy = bar.top; sy <= bar.bottom; sy += 4.0) {
        for (double sx = bar.left; sx <= bar.right; sx += 4.0) samples.push_back({sx, sy});
      }
    }
    if (!plot.series[si].name.empty())
      legend.push_back({plot.series[si].name, color, false, 0.0, MarkerShape::None, 0.0, true});
  }
  finish_axes(canvas, a, plot.axes, size, style, y_label);
  draw_legend(canvas, a, plot.axes.legend, legend, style, samples);
}

void draw_plot(Canvas& canvas, const BoxPlot& plot, ImageSize size, const PlotStyle& style) {
  validate_image_size(size);
  std::vector<BoxStatistics> stats;
  std::vector<std::string> names;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const Distribution& d : plot.groups) {
    stats.push_back(box_statistics(d.values));
    names.push_back(d.name);
    collect_range(d.values, lo, hi);
  }
  const AxisRange xr{0.4, static_cast<double>(std::max<std::size_t>(plot.groups.size(), 1)) + 0.6};
  const AxisRange yr = plot.axes.y_range ? checked(*plot.axes.y_range, "y") : padded_range(lo, hi);
  const Axes2D a = layout_axes(canvas, plot.axes, plot.axes.y_label, size, style, xr, yr, &names);
  const double box_half = 0.3 * (a.px(1.0) - a.px(0.0));  // boxes 0.6 category widths wide
  for (std::size_t gi = 0; gi < stats.size(); ++gi) {
    const BoxStatistics& s = stats[gi];
    if (s.count == 0) continue;
    const Color color = plot.groups[gi].color.value_or(robot_color(gi));
    const double cx = a.px(static_cast<double>(gi + 1));
    const StrokeStyle edge{color, 1.5, false, 0.0, 0.0};
    const Vec2 low_whisker[2] = {{cx, a.py(s.whisker_low)}, {cx, a.py(s.q1)}};
    const Vec2 high_whisker[2] = {{cx, a.py(s.q3)}, {cx, a.py(s.whisker_high)}};
    canvas.stroke_polyline(low_whisker, edge);
    canvas.stroke_polyline(high_whisker, edge);
    for (double w : {s.whisker_low, s.whisker_high}) {
      const Vec2 cap[2] = {{cx - 0.5 * box_half, a.py(w)}, {cx + 0.5 * box_half, a.py(w)}};
      canvas.stroke_polyline(cap, edge);
    }
    const PixelRect box{cx - box_half, a.py(s.q3), cx + box_half, a.py(s.q1)};
    canvas.fill_rect(box, faded(color, 0.65F));
    StrokeStyle outline = edge;
    outline.closed = true;
    canvas.stroke_rect(box, outline);
    const Vec2 median[2] = {{cx - box_half, a.py(s.median)}, {cx + box_half, a.py(s.median)}};
    canvas.stroke_polyline(median, {mix(color, colors::black, 0.35F), 2.5, false, 0.0, 0.0});
    for (double v : s.outliers) {
      const Vec2 p{cx, a.py(v)};
      if (a.area.contains(p.x, p.y)) canvas.stroke_circle(p, 3.0, {color, 1.2, true, 0.0, 0.0});
    }
  }
  finish_axes(canvas, a, plot.axes, size, style, plot.axes.y_label);
}

PlotRenderer::PlotRenderer(ImageSize size, PlotStyle style)
    : size_(size),
      style_(std::move(style)),
      painter_(std::make_unique<OffscreenPainter>(size, style_.fonts, style_.msaa_samples)) {}

PlotRenderer::~PlotRenderer() = default;

template <class Plot>
Image PlotRenderer::render_any(const Plot& plot) {
  draw_plot(painter_->begin(), plot, size_, style_);
  Image image;
  painter_->finish(colors::white, image);
  return image;
}

Image PlotRenderer::render(const LinePlot& plot) { return render_any(plot); }
Image PlotRenderer::render(const Histogram& plot) { return render_any(plot); }
Image PlotRenderer::render(const BoxPlot& plot) { return render_any(plot); }

}  // namespace hybridnav::render
