#include "render/palette.hpp"
#include "render/plot.hpp"
#include "render/png_file.hpp"

#include "render_test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>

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
    for (int x = 0; x < image.width; ++x) n += pixel_near(image, x, y, to_byte(c.r), to_byte(c.g), to_byte(c.b), tol) ? 1 : 0;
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

TEST_CASE("histograms and box plots render", "[render][plot]") {
  PlotRenderer renderer({640, 400});
  Histogram hist;
  hist.axes.x_label = "distance (m)";
  Distribution d;
  d.name = "min distance";
  for (int i = 0; i < 200; ++i) d.values.push_back(0.1 + 0.001 * (i % 50) + 0.002 * (i % 7));
  hist.series.push_back(d);
  hist.bins = 15;
  const Image h = renderer.render(hist);
  CHECK(count_dark(h, 0, 0, h.width, h.height) > 500);
  CHECK(count_color(h, mix(colors::white, robot_color(0), 0.7F), 12) > 1000);  // bar fill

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
