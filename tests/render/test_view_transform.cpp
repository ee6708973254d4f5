#include "render/view_transform.hpp"

#include <catch2/catch.hpp>

#include <stdexcept>

using namespace hybridnav::render;

TEST_CASE("ViewTransform fits a 3.2 m x 2.0 m arena into 1280x800 px with margins", "[render][view]") {
  const WorldBounds arena{-1.6, 1.6, -1.0, 1.0};
  const ViewTransform view(arena, {1280, 800}, 16.0);
  // Limiting axis: (1280 - 32) / 3.2 = 390 px/m vs (800 - 32) / 2.0 = 384 px/m.
  CHECK(view.scale_px_per_m() == Approx(384.0));
  // Height is limiting: 16 px at top and bottom, horizontal slack split evenly.
  const PixelRect r = view.arena_rect();
  CHECK(r.top == Approx(16.0));
  CHECK(r.bottom == Approx(784.0));
  CHECK(r.left == Approx((1280.0 - 3.2 * 384.0) / 2.0));
  CHECK(r.right == Approx(1280.0 - (1280.0 - 3.2 * 384.0) / 2.0));
  // World y up maps to image y down; the origin lands at the image centre.
  const Vec2 origin = view.to_pixel({0.0, 0.0});
  CHECK(origin.x == Approx(640.0));
  CHECK(origin.y == Approx(400.0));
  const Vec2 up = view.to_pixel({0.0, 0.5});
  CHECK(up.y == Approx(400.0 - 0.5 * 384.0));
  const Vec2 right = view.to_pixel({1.0, 0.0});
  CHECK(right.x == Approx(640.0 + 384.0));
}

TEST_CASE("ViewTransform letterboxes and keeps the aspect ratio", "[render][view]") {
  const WorldBounds arena{0.0, 4.0, 0.0, 1.0};  // 4:1 into a square image
  const ViewTransform view(arena, {500, 500}, 10.0);
  CHECK(view.scale_px_per_m() == Approx(120.0));  // (500 - 20) / 4
  const PixelRect r = view.arena_rect();
  CHECK(r.width() == Approx(480.0));
  CHECK(r.height() == Approx(120.0));
  CHECK(r.top == Approx(190.0));  // centred vertically
  CHECK(r.width() / r.height() == Approx(4.0));
}

TEST_CASE("ViewTransform to_world inverts to_pixel", "[render][view]") {
  const ViewTransform view({-1.6, 1.6, -1.0, 1.0}, {333, 211}, 7.0);
  for (const Vec2 p : {Vec2{-1.6, -1.0}, Vec2{0.3, 0.7}, Vec2{1.6, 1.0}, Vec2{-0.25, 0.125}}) {
    const Vec2 back = view.to_world(view.to_pixel(p));
    CHECK(back.x == Approx(p.x).margin(1e-12));
    CHECK(back.y == Approx(p.y).margin(1e-12));
  }
  CHECK(view.to_pixels(0.11) == Approx(0.11 * view.scale_px_per_m()));
}

TEST_CASE("ViewTransform rejects bad bounds and margins", "[render][view][errors]") {
  CHECK_THROWS_AS(ViewTransform({1.0, 1.0, 0.0, 1.0}, {100, 100}, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(ViewTransform({0.0, 1.0, 2.0, 1.0}, {100, 100}, 0.0), std::invalid_argument);
  CHECK_THROWS_WITH(ViewTransform({0.0, 1.0, 0.0, 1.0}, {100, 100}, 60.0), Catch::Contains("margin"));
  CHECK_THROWS_AS(ViewTransform({0.0, 1.0, 0.0, 1.0}, {0, 100}, 0.0), std::invalid_argument);
}
