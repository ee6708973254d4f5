#include "render/view_transform.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hybridnav::render {

ViewTransform::ViewTransform(const WorldBounds& bounds, ImageSize size, double margin_px, double bottom_reserve_px)
    : bounds_(bounds), size_(size) {
  validate_image_size(size);
  const bool finite = std::isfinite(bounds.x_min_m) && std::isfinite(bounds.x_max_m) && std::isfinite(bounds.y_min_m) &&
                      std::isfinite(bounds.y_max_m);
  if (!finite || !(bounds.width_m() > 0.0) || !(bounds.height_m() > 0.0)) {
    throw std::invalid_argument("invalid view bounds x [" + std::to_string(bounds.x_min_m) + ", " +
                                std::to_string(bounds.x_max_m) + "] m, y [" + std::to_string(bounds.y_min_m) + ", " +
                                std::to_string(bounds.y_max_m) + "] m: need finite bounds with max > min");
  }
  const double room_x = static_cast<double>(size.width) - 2.0 * margin_px;
  const double room_y = static_cast<double>(size.height) - 2.0 * margin_px - bottom_reserve_px;
  if (!(margin_px >= 0.0) || !(bottom_reserve_px >= 0.0) || !(room_x >= 1.0) || !(room_y >= 1.0)) {
    throw std::invalid_argument("invalid view margin " + std::to_string(margin_px) + " px for a " +
                                std::to_string(size.width) + "x" + std::to_string(size.height) +
                                " px image: the margins leave no room for the arena");
  }
  scale_ = std::min(room_x / bounds.width_m(), room_y / bounds.height_m());
  offset_x_px_ = 0.5 * (static_cast<double>(size.width) - scale_ * bounds.width_m());
  offset_y_px_ = 0.5 * (static_cast<double>(size.height) - bottom_reserve_px - scale_ * bounds.height_m());
}

PixelRect ViewTransform::arena_rect() const {
  const Vec2 top_left = to_pixel({bounds_.x_min_m, bounds_.y_max_m});
  const Vec2 bottom_right = to_pixel({bounds_.x_max_m, bounds_.y_min_m});
  return {top_left.x, top_left.y, bottom_right.x, bottom_right.y};
}

}  // namespace hybridnav::render
