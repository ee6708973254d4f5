#include "render/canvas.hpp"
#include "render/polygon_triangulation.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace hybridnav::render;

namespace {

double triangles_area(const DrawList& list) {
  double area = 0.0;
  for (std::size_t i = 0; i + 2 < list.vertices.size(); i += 3) {
    const Vertex& a = list.vertices[i];
    const Vertex& b = list.vertices[i + 1];
    const Vertex& c = list.vertices[i + 2];
    area += 0.5 * std::abs((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y));
  }
  return area;
}

}  // namespace

TEST_CASE("ear clipping covers a concave polygon exactly", "[render][canvas]") {
  // An L shape (area 3) in both orientations.
  std::vector<Vec2> l_shape{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  for (int pass = 0; pass < 2; ++pass) {
    const auto triangles = triangulate_polygon(l_shape);
    REQUIRE(triangles.size() == l_shape.size() - 2);
    double area = 0.0;
    for (const auto& t : triangles) {
      area += std::abs(cross(l_shape[t[1]] - l_shape[t[0]], l_shape[t[2]] - l_shape[t[0]])) * 0.5;
    }
    CHECK(area == Approx(3.0));
    std::reverse(l_shape.begin(), l_shape.end());
  }
  CHECK(signed_area(std::vector<Vec2>{{0, 0}, {1, 0}, {0, 1}}) == Approx(0.5));
}

TEST_CASE("a stroked segment is a quad of the requested width", "[render][canvas]") {
  FontAtlas fonts;
  Canvas canvas(fonts);
  const Vec2 segment[2] = {{10.0, 20.0}, {110.0, 20.0}};
  canvas.stroke_polyline(segment, {colors::black, 4.0, false, 0.0, 0.0});
  const DrawList& list = canvas.draw_list();
  REQUIRE(list.triangle_count() == 2);
  CHECK(triangles_area(list) == Approx(100.0 * 4.0));
  for (const Vertex& v : list.vertices) {
    CHECK(std::abs(v.y - 20.0F) == Approx(2.0F));
    CHECK(v.u < 0.0F);  // solid colour, no texture
  }
}

TEST_CASE("a closed stroke around a square has mitred corners", "[render][canvas]") {
  FontAtlas fonts;
  Canvas canvas(fonts);
  canvas.stroke_rect({0.0, 0.0, 50.0, 50.0}, {colors::black, 2.0, true, 0.0, 0.0});
  // Ring between the 51x51 and 49x49 squares centred on the edges.
  CHECK(triangles_area(canvas.draw_list()) == Approx(52.0 * 52.0 - 48.0 * 48.0));
}

TEST_CASE("dashes cover about dash / (dash + gap) of a line", "[render][canvas]") {
  FontAtlas fonts;
  Canvas canvas(fonts);
  const Vec2 line[2] = {{0.0, 0.0}, {1000.0, 0.0}};
  canvas.stroke_polyline(line, {colors::black, 2.0, false, 6.0, 4.0});
  CHECK(triangles_area(canvas.draw_list()) == Approx(2.0 * 1000.0 * 0.6).epsilon(0.01));
}

TEST_CASE("filled circles approximate the disc area", "[render][canvas]") {
  FontAtlas fonts;
  Canvas canvas(fonts);
  canvas.fill_circle({100.0, 100.0}, 40.0, colors::black);
  CHECK(triangles_area(canvas.draw_list()) == Approx(std::numbers::pi * 1600.0).epsilon(0.005));
}

TEST_CASE("text measurement grows with the text and the font size", "[render][canvas][text]") {
  FontAtlas fonts;
  Canvas canvas(fonts);
  const TextExtent one = canvas.measure_text("t = 1.0 s", 16.0);
  const TextExtent two = canvas.measure_text("t = 1.0 s t = 1.0 s", 16.0);
  const TextExtent big = canvas.measure_text("t = 1.0 s", 32.0);
  CHECK(one.width_px > 30.0);
  CHECK(two.width_px > 1.9 * one.width_px);
  CHECK(big.width_px > 1.8 * one.width_px);
  CHECK(one.height_px == Approx(one.ascender_px + one.descender_px));
  const TextExtent two_lines = canvas.measure_text("a\nb", 16.0);
  CHECK(two_lines.height_px > 1.8 * one.height_px);
  // Drawing emits textured quads (u >= 0) and reports a box of the measured size.
  TextStyle style;
  style.size_px = 16.0;
  const PixelRect box = canvas.draw_text({50.0, 50.0}, "t = 1.0 s", style);
  CHECK(box.width() == Approx(one.width_px));
  CHECK(canvas.draw_list().triangle_count() == 2 * 6);  // t = 1 . 0 s: 6 glyphs, spaces have no quad
  CHECK(canvas.draw_list().vertices.front().u >= 0.0F);
}

TEST_CASE("missing font files give a clear error", "[render][text][errors]") {
  FontFiles files;
  files.bold = "/nonexistent/hybridnav/NoSuchFont-Bold.ttf";
  CHECK_THROWS_WITH(FontAtlas(files), Catch::Contains("cannot load font /nonexistent/hybridnav/NoSuchFont-Bold.ttf"));
}

TEST_CASE("UTF-8 decoding", "[render][text]") {
  CHECK(decode_utf8("ab") == U"ab");
  CHECK(decode_utf8("\xCE\xB8 = 1\xC2\xB0") == U"\u03B8 = 1\u00B0");
  CHECK(decode_utf8("\xFF") == U"\uFFFD");
  CHECK(decode_utf8("\xE2\x82") == U"\uFFFD\uFFFD");  // truncated sequence
}
