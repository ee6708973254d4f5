#pragma once
// An axis-aligned rectangle in image pixel coordinates (x right, y down, origin at the top-left corner).

#include <algorithm>

namespace hybridnav::render {

/// Rectangle [left, right] x [top, bottom] in pixels (px, y down); empty when right <= left or bottom <= top.
struct PixelRect {
  double left{0.0};
  double top{0.0};
  double right{0.0};
  double bottom{0.0};

  /// right - left (px).
  double width() const { return right - left; }
  /// bottom - top (px).
  double height() const { return bottom - top; }
  /// Whether the point (x, y) (px) lies inside or on the edge.
  bool contains(double x, double y) const { return x >= left && x <= right && y >= top && y <= bottom; }
  /// The rectangle grown by d px on every side (shrunk for d < 0).
  PixelRect inflated(double d) const { return {left - d, top - d, right + d, bottom + d}; }
  /// Smallest rectangle holding both.
  PixelRect united(const PixelRect& o) const {
    return {std::min(left, o.left), std::min(top, o.top), std::max(right, o.right), std::max(bottom, o.bottom)};
  }
};

}  // namespace hybridnav::render
