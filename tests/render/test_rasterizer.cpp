#include "render/canvas.hpp"
#include "render/rasterizer.hpp"

#include "render_test_support.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <stdexcept>

using namespace hybridnav::render;
using namespace hybridnav::render::test;

TEST_CASE("the offscreen context is GL 3.3+ core profile", "[render][gl]") {
  Rasterizer rasterizer(create_offscreen_gl_context());
  const std::string description = rasterizer.gl_description();
  INFO(description);
  int major = 0;
  int minor = 0;
  REQUIRE(std::sscanf(description.c_str(), "%d.%d", &major, &minor) == 2);
  CHECK((major > 3 || (major == 3 && minor >= 3)));
  CHECK(description.find("Core Profile") != std::string::npos);
  CHECK(rasterizer.max_image_side() >= 4096);
  CHECK(rasterizer.msaa_samples() == 4);
}

TEST_CASE("an empty draw list gives the background colour everywhere", "[render][gl]") {
  Rasterizer rasterizer(create_offscreen_gl_context());
  FontAtlas fonts;
  Image image;
  rasterizer.rasterize(DrawList{}, fonts, {64, 48}, Color::rgb8(10, 200, 30), image);
  REQUIRE(image.width == 64);
  REQUIRE(image.height == 48);
  for (int y = 0; y < 48; ++y) {
    for (int x = 0; x < 64; ++x) REQUIRE(pixel_near(image, x, y, 10, 200, 30, 0));
  }
}

TEST_CASE("geometry lands at its pixel coordinates, rows top to bottom, edges antialiased", "[render][gl]") {
  Rasterizer rasterizer(create_offscreen_gl_context());
  FontAtlas fonts;
  Canvas canvas(fonts);
  // A black rectangle whose left edge splits column 10 in half; top-left origin, y down.
  canvas.fill_rect({10.5, 4.0, 30.0, 12.0}, colors::black);
  Image image;
  rasterizer.rasterize(canvas.draw_list(), fonts, {40, 30}, colors::white, image);
  CHECK(pixel_near(image, 20, 8, 0, 0, 0, 0));        // inside
  CHECK(pixel_near(image, 20, 2, 255, 255, 255, 0));  // above: the image is not flipped
  CHECK(pixel_near(image, 20, 20, 255, 255, 255, 0));
  CHECK(pixel_near(image, 8, 8, 255, 255, 255, 0));
  const int half = image.pixel(10, 8)[0];
  CHECK(half > 60);  // 4x MSAA: two of four samples covered
  CHECK(half < 200);
}

TEST_CASE("one rasterizer serves several sizes and rejects impossible ones", "[render][gl][errors]") {
  Rasterizer rasterizer(create_offscreen_gl_context());
  FontAtlas fonts;
  Image image;
  for (const ImageSize size : {ImageSize{100, 50}, ImageSize{31, 77}, ImageSize{100, 50}}) {
    rasterizer.rasterize(DrawList{}, fonts, size, colors::white, image);
    CHECK(image.size() == size);
    CHECK(image.rgba.size() == static_cast<std::size_t>(size.width * size.height * 4));
  }
  CHECK_THROWS_AS(rasterizer.rasterize(DrawList{}, fonts, {0, 10}, colors::white, image), std::invalid_argument);
  CHECK_THROWS_WITH(rasterizer.rasterize(DrawList{}, fonts, {20000, 10}, colors::white, image),
                    Catch::Contains("20000x10"));
}
