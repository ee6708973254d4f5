#pragma once
// A rendered picture in memory: RGBA8 pixels, rows stored top to bottom.

#include "common/image_limits.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace hybridnav::render {

/// Width and height of an image in pixels.
struct ImageSize {
  int width{1280};
  int height{800};

  friend constexpr bool operator==(const ImageSize&, const ImageSize&) = default;
};

/// Largest width or height accepted anywhere in render/ (px); the GL driver may allow less.
inline constexpr int max_image_side_px = common::kMaxImageSidePx;

/// Throws std::invalid_argument naming the size unless 1 <= width, height <= limit_px (px).
void validate_image_size(ImageSize size, int limit_px = max_image_side_px);

/// An RGBA8 image (straight alpha): row 0 is the top row; pixel (x, y) starts at 4 * (y * width + x).
struct Image {
  int width{0};
  int height{0};
  std::vector<std::uint8_t> rgba{};

  /// An image of the given size filled with one RGBA8 value; validates the size.
  static Image filled(ImageSize size, std::uint8_t r, std::uint8_t g, std::uint8_t b, std::uint8_t a = 255);

  /// Width and height (px).
  ImageSize size() const { return {width, height}; }
  /// Pointer to the 4 bytes of pixel (x px from the left, y px from the top); unchecked.
  const std::uint8_t* pixel(int x, int y) const {
    return rgba.data() +
           4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
  }
  /// Mutable pointer to the 4 bytes of pixel (x, y) (px from the top-left corner); unchecked.
  std::uint8_t* pixel(int x, int y) {
    return rgba.data() +
           4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
  }
  /// Whether (x, y) is inside the image (px).
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
};

}  // namespace hybridnav::render
