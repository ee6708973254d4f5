#include "render/palette.hpp"
#include "render/plot.hpp"
#include "render/png_file.hpp"

#include "render_test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>

using namespace hybridnav::render;
using namespace hybridnav::render::test;

namespace {

// Longest run of dark pixels in row y / column x.
int dark_run_row(const Image& image, int y) {
  int best = 0;
  int run = 0;
  for (int x = 0; x < image.width; ++x) {
    run = pixel_dark(image, x, y, 80) ? run + 1 : 0;
    best = std::max(best, run);
  }
  return best;
}

int dark_run_column(const Image& image, int x) {
  int best = 0;
  int run = 0;
  for (int y = 0; y < image.height; ++y) {
    run = pixel_dark(image, x, y, 80) ? run + 1 : 0;
    best = std::max(best, run);
  }
  return best;
}

int count_color(const Image& image, Color c, int tol) {
  int n = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x)
      n += pixel_near(image, x, y, to_byte(c.r), to_byte(c.g), to_byte(c.b), tol) ? 1 : 0;
  }
  return n;
}

}  // namespace

TEST_CASE("nice ticks are round numbers inside the range", "[render][plot]") {
  const std::vector<double> t = nice_ticks(0.0, 1.0, 5);
  REQUIRE(t.size() == 6);
  for (std::size_t i = 0; i < t.size(); ++i) CHECK(t[i] == Approx(0.2 * static_cast<double>(i)).margin(1e-12));
  const std::vector<double> u = nice_ticks(-3.7, 12.2, 6);
  REQUIRE_FALSE(u.empty());
  CHECK(u.front() >= -3.7);
  CHECK(u.back() <= 12.2);
  CHECK(u[1] - u[0] == Approx(2.0));
  CHECK(nice_ticks(1.0, 1.0).empty());
  CHECK(format_tick(0.30000000000000004, 0.1) == "0.3");
  CHECK(format_tick(-1e-17, 0.1) == "0");
  CHECK(format_tick(20.0, 5.0) == "20");
  CHECK(format_tick(0.015, 0.005) == "0.015");
}

TEST_CASE("box statistics: quartiles, whiskers and outliers", "[render][plot]") {
  const BoxStatistics s = box_statistics({9, 1, 8, 2, 7, 3, 6, 4, 5});
  CHECK(s.count == 9);
  CHECK(s.q1 == Approx(3.0));
  CHECK(s.median == Approx(5.0));
  CHECK(s.q3 == Approx(7.0));
  CHECK(s.whisker_low == Approx(1.0));
  CHECK(s.whisker_high == Approx(9.0));
  CHECK(s.outliers.empty());
  const BoxStatistics o = box_statistics({1, 2, 3, 4, 5, 6, 7, 8, 9, 100, std::nan("")});
  CHECK(o.count == 10);
  REQUIRE(o.outliers.size() == 1);
  CHECK(o.outliers[0] == 100.0);
  CHECK(o.whisker_high == 9.0);
}

TEST_CASE("a line plot renders with axes, tick labels and its series", "[render][plot]") {
  PlotRenderer renderer({800, 500});
  LinePlot plot;
  plot.axes.title = "error vs lookahead";
  plot.axes.x_label = "lookahead (m)";
  plot.axes.y_label = "error (m)";
  for (int k = 0; k < 2; ++k) {
    PlotSeries s;
    s.name = "series " + std::to_string(k);
    for (int i = 0; i <= 10; ++i) {
      s.x.push_back(0.01 * i);
      s.y.push_back(k + std::sin(0.5 * i));
    }
    plot.series.push_back(s);
  }
  const Image image = renderer.render(plot);
  REQUIRE(image.size() == ImageSize{800, 500});
  // The plot frame: a long dark horizontal line (x axis) and a long vertical one (y axis).
  int axis_row = -1;
  for (int y = image.height - 1; y >= 0 && axis_row < 0; --y) {
    if (dark_run_row(image, y) > image.width * 6 / 10) axis_row = y;
  }
  int axis_col = -1;
  for (int x = 0; x < image.width && axis_col < 0; ++x) {
    if (dark_run_column(image, x) > image.height * 6 / 10) axis_col = x;
  }
  REQUIRE(axis_row > image.height / 2);
  REQUIRE(axis_col > 0);
  REQUIRE(axis_col < image.width / 4);
  // Tick labels and the x title under the axis; tick labels and the y title left of it.
  CHECK(count_dark(image, axis_col, axis_row + 4, image.width, image.height) > 150);
  CHECK(count_dark(image, 0, 0, axis_col - 2, axis_row) > 150);
  // The title above the plot area.
  CHECK(count_dark(image, 0, 0, image.width, 30) > 100);
  // Both series, in their palette colours, inside the plot area.
  CHECK(count_color(image, robot_color(0), 10) > 300);
  CHECK(count_color(image, robot_color(1), 10) > 300);
}

TEST_CASE("box plots render; bad histograms and line plots are refused", "[render][plot]") {
  PlotRenderer renderer({640, 400});
  Histogram hist;
  Distribution d;
  for (int i = 0; i < 20; ++i) d.values.push_back(0.1 * i);
  hist.series.push_back(d);

  BoxPlot box;
  box.axes.y_label = "time (s)";
  for (int g = 0; g < 3; ++g) {
    Distribution group;
    group.name = "group " + std::to_string(g);
    for (int i = 0; i < 40; ++i) group.values.push_back(10.0 * g + (i % 9));
    box.groups.push_back(group);
  }
  const Image b = renderer.render(box);
  for (int g = 0; g < 3; ++g) CHECK(count_color(b, robot_color(static_cast<std::size_t>(g)), 10) > 100);

  Histogram bad = hist;
  bad.bins = 0;
  CHECK_THROWS_WITH(renderer.render(bad), Catch::Contains("bin count 0"));
  LinePlot mismatched;
  PlotSeries bad_series;
  bad_series.name = "bad";
  bad_series.x = {1.0, 2.0};
  bad_series.y = {1.0};
  mismatched.series.push_back(bad_series);
  CHECK_THROWS_WITH(renderer.render(mismatched), Catch::Contains("2 x values but 1 y values"));
}

TEST_CASE("an empty plot still draws axes", "[render][plot]") {
  PlotRenderer renderer({400, 300});
  const Image image = renderer.render(LinePlot{});
  int long_rows = 0;
  for (int y = 0; y < image.height; ++y) long_rows += dark_run_row(image, y) > 250 ? 1 : 0;
  CHECK(long_rows >= 2);  // top and bottom of the frame
}

namespace {

// The plot area's frame found in the pixels: the outermost long dark rows and columns.
struct FoundFrame {
  int left{-1}, top{-1}, right{-1}, bottom{-1};
};

FoundFrame find_frame(const Image& image) {
  FoundFrame f;
  for (int y = 0; y < image.height; ++y) {
    if (dark_run_row(image, y) > image.width / 2) {
      if (f.top < 0) f.top = y;
      f.bottom = y;
    }
  }
  for (int x = 0; x < image.width; ++x) {
    if (dark_run_column(image, x) > image.height / 2) {
      if (f.left < 0) f.left = x;
      f.right = x;
    }
  }
  return f;
}

// Mean row (or column) of the pixels near colour c in column x (row y) (px, pixel centres); -1 if none.
double colour_centroid_in_column(const Image& image, int x, Color c, int tol = 40) {
  double sum = 0.0;
  int n = 0;
  for (int y = 0; y < image.height; ++y) {
    if (pixel_near(image, x, y, to_byte(c.r), to_byte(c.g), to_byte(c.b), tol)) {
      sum += y + 0.5;
      ++n;
    }
  }
  return n ? sum / n : -1.0;
}

double colour_centroid_in_row(const Image& image, int y, Color c, int tol = 40) {
  double sum = 0.0;
  int n = 0;
  for (int x = 0; x < image.width; ++x) {
    if (pixel_near(image, x, y, to_byte(c.r), to_byte(c.g), to_byte(c.b), tol)) {
      sum += x + 0.5;
      ++n;
    }
  }
  return n ? sum / n : -1.0;
}

// The extent (first, last row) of colour c in column x; {-1, -1} if none.
std::pair<int, int> colour_extent_in_column(const Image& image, int x, Color c, int tol = 40) {
  int first = -1, last = -1;
  for (int y = 0; y < image.height; ++y) {
    if (pixel_near(image, x, y, to_byte(c.r), to_byte(c.g), to_byte(c.b), tol)) {
      if (first < 0) first = y;
      last = y;
    }
  }
  return {first, last};
}

constexpr Color kRed = Color::rgb8(220, 0, 0);
constexpr Color kBlue = Color::rgb8(0, 0, 220);
constexpr Color kGreen = Color::rgb8(0, 160, 0);

}  // namespace

TEST_CASE("histogram bars: one per bin, as high as the bin's count, over the bin's x range", "[render][plot]") {
  PlotRenderer renderer({800, 500});
  Histogram hist;
  hist.axes.grid = false;
  hist.axes.legend = LegendPlacement::None;
  hist.axes.x_label = "distance (m)";
  hist.axes.x_range = AxisRange{0.0, 10.0};
  hist.bins = 5;  // [0, 2), [2, 4), [4, 6), [6, 8), [8, 10]
  const int counts[5] = {3, 12, 0, 7, 18};
  Distribution d;
  d.name = "min distance";
  d.color = kBlue;
  for (int b = 0; b < 5; ++b) {
    for (int i = 0; i < counts[b]; ++i) d.values.push_back(2.0 * b + 0.1 + 1.8 * i / std::max(1, counts[b]));
  }
  d.values.back() = 10.0;  // the range's end belongs to the last bin
  // Outside the x range or not finite: in no bin.
  for (const double v : {-0.5, 10.5, std::nan(""), std::numeric_limits<double>::infinity()}) d.values.push_back(v);
  hist.series.push_back(d);

  for (const bool fixed_y : {true, false}) {
    INFO((fixed_y ? "y range 0..20" : "automatic y range (0 to 1.08 x the largest count)"));
    if (fixed_y)
      hist.axes.y_range = AxisRange{0.0, 20.0};
    else
      hist.axes.y_range.reset();
    const double y_max = fixed_y ? 20.0 : 18.0 * 1.08;
    const Image image = renderer.render(hist);
    const FoundFrame f = find_frame(image);
    REQUIRE(f.left > 0);
    REQUIRE(f.right > f.left + 300);
    REQUIRE(f.bottom > f.top + 200);
    const double left = f.left + 0.5, right = f.right + 0.5, top = f.top + 0.5, bottom = f.bottom + 0.5;
    const auto column_of = [&](double x) { return left + x / 10.0 * (right - left); };
    const auto row_of = [&](double count) { return bottom - count / y_max * (bottom - top); };
    // A bar is the series colour at 70 % over white, outlined in the colour itself: bluish pixels.
    const auto bluish = [&](int x, int y) {
      const std::uint8_t* p = image.pixel(x, y);
      return p[2] > 150 && p[2] - p[0] > 100 && p[2] - p[1] > 100;
    };
    for (int b = 0; b < 5; ++b) {
      CAPTURE(b, counts[b]);
      const int x = static_cast<int>(column_of(2.0 * b + 1.0));  // the bin's centre column
      int first = -1, last = -1;
      for (int y = 0; y < image.height; ++y) {
        if (!bluish(x, y)) continue;
        if (first < 0) first = y;
        last = y;
      }
      if (counts[b] == 0) {
        CHECK(first == -1);
        continue;
      }
      REQUIRE(first >= 0);
      INFO("bar top row " << first << ", expected " << row_of(counts[b]) << "; bottom row " << last << ", axis "
                          << bottom);
      CHECK(std::abs(first + 0.5 - row_of(counts[b])) <= 2.0);
      CHECK(std::abs(last + 0.5 - bottom) <= 2.0);
      // The bar spans its bin: bluish just inside both bin edges, halfway up the bar.
      const int y = static_cast<int>(0.5 * (row_of(counts[b]) + bottom));
      CHECK(bluish(static_cast<int>(column_of(2.0 * b + 0.1)), y));
      CHECK(bluish(static_cast<int>(column_of(2.0 * b + 1.9)), y));
    }
    // Nothing bluish left of the first bin or above the tallest bar.
    for (int y = f.top + 1; y < f.bottom; ++y) CHECK_FALSE(bluish(static_cast<int>(column_of(0.0)) - 3, y));
    for (int x = f.left + 1; x < f.right; ++x) {
      for (int y = f.top + 1; y < static_cast<int>(row_of(18.0)) - 2; ++y) REQUIRE_FALSE(bluish(x, y));
    }
  }
}

TEST_CASE("log ticks are powers of ten, or 1-2-5 steps inside a decade", "[render][plot]") {
  const std::vector<double> t = log_ticks(1e-6, 10.0, 6);
  REQUIRE(t.size() >= 3);
  for (double v : t) {
    const double e = std::log10(v);
    CHECK(e == Approx(std::round(e)).margin(1e-9));
    CHECK(v >= 1e-6);
    CHECK(v <= 10.0 * (1 + 1e-12));
  }
  CHECK(t.size() <= 8);
  const std::vector<double> u = log_ticks(0.3, 4.0, 6);
  REQUIRE(u.size() >= 3);
  CHECK(u.front() == Approx(0.5));
  CHECK(u[1] == Approx(1.0));
  CHECK(u[2] == Approx(2.0));
  CHECK(log_ticks(-1.0, 10.0).empty());
}

TEST_CASE("log tick labels write every decade the same way", "[render][plot]") {
  // 0.005 .. 0.05 gives 1-2-5 ticks: plain decimals throughout, no "10⁻²" among them.
  const std::vector<std::string> mid = log_tick_labels(log_ticks(0.004, 0.06, 6));
  REQUIRE(mid.size() >= 3);
  for (const auto& l : mid) CHECK(l.find("10\u207b") == std::string::npos);
  CHECK(mid.front() == "0.005");
  // Powers of ten only: all in the 10ⁿ form.
  const std::vector<std::string> powers = log_tick_labels({1e-6, 1e-4, 1e-2, 1.0});
  CHECK(powers == std::vector<std::string>{"10\u207b\u2076", "10\u207b\u2074", "10\u207b\u00b2", "1"});
  // 1-2-5 ticks far from 1: every one as m·10ⁿ.
  const std::vector<std::string> small = log_tick_labels({5e-6, 1e-5, 2e-5});
  CHECK(small == std::vector<std::string>{"5\u00b710\u207b\u2076", "10\u207b\u2075", "2\u00b710\u207b\u2075"});
}

TEST_CASE("plot pixels: series land within 2 px of their axis positions, linear and log", "[render][plot]") {
  PlotRenderer renderer({800, 500});
  for (const bool log : {false, true}) {
    INFO((log ? "log axes" : "linear axes"));
    LinePlot plot;
    plot.axes.grid = false;
    plot.axes.legend = LegendPlacement::None;
    plot.axes.x_label = "x";
    plot.axes.y_label = "y";
    const AxisRange xr = log ? AxisRange{1e-2, 1e3} : AxisRange{-2.0, 8.0};
    const AxisRange yr = log ? AxisRange{1e-6, 1e2} : AxisRange{0.0, 50.0};
    plot.axes.x_range = xr;
    plot.axes.y_range = yr;
    if (log) {
      plot.axes.x_scale = AxisScale::Log10;
      plot.axes.y_scale = AxisScale::Log10;
    }
    const std::vector<double> y_values = log ? std::vector<double>{1e-4, 3.0} : std::vector<double>{12.5, 41.0};
    const double x_value = log ? 2.0 : 5.5;
    const double x_series_from = log ? 1e-2 : -2.0, x_series_to = log ? 1e3 : 8.0;
    PlotSeries a{"a", {x_series_from, x_series_to}, {y_values[0], y_values[0]}, kRed, true, 2.0, MarkerShape::None};
    PlotSeries b{"b", {x_series_from, x_series_to}, {y_values[1], y_values[1]}, kBlue, true, 2.0, MarkerShape::None};
    plot.series = {a, b};
    plot.references.push_back({"", true, x_value, kGreen, 2.0, 0.0, 0.0});
    const Image image = renderer.render(plot);
    const FoundFrame f = find_frame(image);
    REQUIRE(f.left > 0);
    REQUIRE(f.top > 0);
    REQUIRE(f.right > f.left + 300);
    REQUIRE(f.bottom > f.top + 200);
    const auto map = [log](double v, const AxisRange& r) {
      return log ? (std::log10(v) - std::log10(r.min)) / (std::log10(r.max) - std::log10(r.min))
                 : (v - r.min) / (r.max - r.min);
    };
    // The frame lines are about 1 px wide at the area's edges: their centres.
    const double left = f.left + 0.5, right = f.right + 0.5, top = f.top + 0.5, bottom = f.bottom + 0.5;
    const int probe_x = (f.left + f.right) / 3;
    for (std::size_t i = 0; i < 2; ++i) {
      const double expected = bottom - map(y_values[i], yr) * (bottom - top);
      const double found = colour_centroid_in_column(image, probe_x, i == 0 ? kRed : kBlue);
      INFO("y value " << y_values[i] << ": expected row " << expected << ", found " << found);
      CHECK(std::abs(found - expected) <= 2.0);
    }
    const double expected_x = left + map(x_value, xr) * (right - left);
    const double found_x = colour_centroid_in_row(image, (f.top + f.bottom) / 2, kGreen);
    INFO("x value " << x_value << ": expected column " << expected_x << ", found " << found_x);
    CHECK(std::abs(found_x - expected_x) <= 2.0);
  }
}

TEST_CASE("plot legend: one entry per series, none over the data", "[render][plot]") {
  PlotRenderer renderer({800, 500});
  LinePlot plot;
  plot.axes.grid = false;
  plot.axes.x_range = AxisRange{0.0, 10.0};
  plot.axes.y_range = AxisRange{0.0, 10.0};
  const Color colours[3] = {kRed, kBlue, kGreen};
  for (int i = 0; i < 3; ++i) {
    // Short lines in the lower-left corner only.
    plot.series.push_back({"series " + std::to_string(i),
                           {0.5, 2.0},
                           {1.0 + 0.5 * i, 1.0 + 0.5 * i},
                           colours[i],
                           true,
                           2.0,
                           MarkerShape::Square});
  }
  plot.axes.legend = LegendPlacement::None;
  const Image without = renderer.render(plot);
  plot.axes.legend = LegendPlacement::Best;
  const Image with = renderer.render(plot);
  // Each colour appears in the upper half of the plot only in the legend.
  const auto count_upper = [](const Image& image, Color c) {
    int n = 0;
    for (int y = 0; y < image.height / 2; ++y) {
      for (int x = 0; x < image.width; ++x)
        n += pixel_near(image, x, y, to_byte(c.r), to_byte(c.g), to_byte(c.b), 40) ? 1 : 0;
    }
    return n;
  };
  for (const Color c : colours) {
    CHECK(count_upper(without, c) == 0);
    CHECK(count_upper(with, c) >= 20);
  }
  // Data filling every corner: the legend moves right of the plot area (nothing of it inside).
  LinePlot full = plot;
  full.series.clear();
  for (int i = 0; i < 3; ++i) {
    PlotSeries s{"filling " + std::to_string(i), {}, {}, colours[i], true, 2.0, MarkerShape::None};
    for (int k = 0; k <= 200; ++k) {
      s.x.push_back(k * 0.05);
      s.y.push_back(5.0 + 4.9 * std::sin(k * 0.05 * 3.0 + i));
    }
    full.series.push_back(s);
  }
  FontAtlas atlas;
  Canvas probe_canvas(atlas);
  const PlotLayout layout = draw_plot(probe_canvas, full, {800, 500}, PlotStyle{});
  CHECK(layout.legend_outside);
  const Image outside = renderer.render(full);
  const FoundFrame f = find_frame(outside);
  int legend_text = 0;
  for (int y = 0; y < outside.height; ++y) {
    for (int x = f.right + 4; x < outside.width; ++x) legend_text += pixel_dark(outside, x, y, 100) ? 1 : 0;
  }
  CHECK(legend_text > 50);
}

TEST_CASE("plot error bars span their interval", "[render][plot]") {
  PlotRenderer renderer({600, 400});
  LinePlot plot;
  plot.axes.grid = false;
  plot.axes.legend = LegendPlacement::None;
  plot.axes.x_range = AxisRange{0.0, 4.0};
  plot.axes.y_range = AxisRange{-0.05, 1.05};
  // 7 of 10: the 95 % Wilson interval is [0.3968, 0.8922] (z = 1.96).
  const double n = 10.0, p = 0.7, z = 1.959963984540054;
  const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n);
  REQUIRE(centre - half == Approx(0.3968).margin(1e-4));
  REQUIRE(centre + half == Approx(0.8922).margin(1e-4));
  PlotSeries s{"", {2.0}, {p}, kRed, false, 2.0, MarkerShape::None};
  s.y_low = {centre - half};
  s.y_high = {centre + half};
  plot.series = {s};
  const Image image = renderer.render(plot);
  const FoundFrame f = find_frame(image);
  const double top = f.top + 0.5, bottom = f.bottom + 0.5, left = f.left + 0.5, right = f.right + 0.5;
  const int x = static_cast<int>(left + 0.5 * (right - left));
  const auto [first, last] = colour_extent_in_column(image, x, kRed, 60);
  const auto row = [&](double v) { return bottom - (v + 0.05) / 1.1 * (bottom - top); };
  INFO("bar rows " << first << " .. " << last << ", expected " << row(centre + half) << " .. " << row(centre - half));
  CHECK(std::abs((first + 0.5) - row(centre + half)) <= 2.0);
  CHECK(std::abs((last + 0.5) - row(centre - half)) <= 2.0);
}
