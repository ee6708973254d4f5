#pragma once
// The world-to-pixel mapping of a frame: an axis-aligned world rectangle (m, x right / y up) fitted
// inside the image with margins, aspect ratio kept, centred (letterboxed). Pure arithmetic, no GL.

#include "render/image.hpp"
#include "render/pixel_rect.hpp"
#include "render/vec2.hpp"

namespace hybridnav::render {

/// An axis-aligned rectangle of the world frame (m): the arena shown by a frame.
struct WorldBounds {
  double x_min_m{-1.6};
  double x_max_m{1.6};
  double y_min_m{-1.0};
  double y_max_m{1.0};

  /// x_max_m - x_min_m (m).
  double width_m() const { return x_max_m - x_min_m; }
  /// y_max_m - y_min_m (m).
  double height_m() const { return y_max_m - y_min_m; }
};

/// Maps world points (m, y up) to image pixel coordinates (px, x right, y down, origin at the image's
/// top-left corner; pixel (i, j) covers [i, i+1) x [j, j+1), so its centre is (i + 0.5, j + 0.5)).
class ViewTransform {
 public:
  /// Fits `bounds` into an image of `size` leaving at least margin_px on each side, centred, same scale on
  /// both axes; throws std::invalid_argument for empty or non-finite bounds or a margin leaving no room.
  /// bottom_reserve_px keeps that many pixels free below the margin (a legend band under the arena).
  ViewTransform(const WorldBounds& bounds, ImageSize size, double margin_px, double bottom_reserve_px = 0.0);

  /// Pixel position (px, y down) of a world point (m, y up).
  Vec2 to_pixel(Vec2 world_m) const {
    return {offset_x_px_ + (world_m.x - bounds_.x_min_m) * scale_,
            offset_y_px_ + (bounds_.y_max_m - world_m.y) * scale_};
  }
  /// World point (m, y up) at a pixel position (px, y down): the inverse of to_pixel.
  Vec2 to_world(Vec2 pixel) const {
    return {bounds_.x_min_m + (pixel.x - offset_x_px_) / scale_, bounds_.y_max_m - (pixel.y - offset_y_px_) / scale_};
  }
  /// Length in px of a world length in m.
  double to_pixels(double length_m) const { return length_m * scale_; }
  /// Pixels per metre (px/m), equal on both axes.
  double scale_px_per_m() const { return scale_; }
  /// Where the world bounds land in the image (px).
  PixelRect arena_rect() const;
  /// The world bounds being shown (m).
  const WorldBounds& bounds() const { return bounds_; }
  /// Image size (px).
  ImageSize image_size() const { return size_; }

 private:
  WorldBounds bounds_{};
  ImageSize size_{};
  double scale_{1.0};
  double offset_x_px_{0.0};
  double offset_y_px_{0.0};
};

}  // namespace hybridnav::render
