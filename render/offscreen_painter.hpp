#pragma once
// The one offscreen painting pipeline that frames and plots share: fonts, a canvas to append
// shapes and text to, and the GL rasterizer that turns the canvas into pixels.

#include "render/canvas.hpp"
#include "render/color.hpp"
#include "render/font_atlas.hpp"
#include "render/image.hpp"
#include "render/rasterizer.hpp"

#include <memory>
#include <string>

namespace hybridnav::render {

/// Paints images of one fixed size with its own GL context; reuse it for sequences. Not thread-safe.
class OffscreenPainter {
 public:
  /// Sets up the fonts, canvas and GL context for images of `size` (px); throws
  /// std::invalid_argument for a size outside 1..16384 px or beyond the driver's renderbuffer limit,
  /// std::runtime_error when the GL context or a font cannot be created.
  OffscreenPainter(ImageSize size, const FontFiles& fonts, int msaa_samples);
  ~OffscreenPainter();
  OffscreenPainter(const OffscreenPainter&) = delete;
  OffscreenPainter& operator=(const OffscreenPainter&) = delete;

  /// The canvas, emptied: append the picture to it, then call finish().
  Canvas& begin();
  /// The canvas as it is (e.g. to measure text before drawing).
  Canvas& canvas() { return *canvas_; }
  /// Rasterizes what was appended since begin() over a `background` fill into `out` (RGBA8, rows top to bottom).
  void finish(Color background, Image& out);

  /// Size of every painted image (px).
  ImageSize size() const { return size_; }
  /// GL version and renderer strings, for logs.
  std::string gl_description() const { return rasterizer_->gl_description(); }

 private:
  ImageSize size_{};
  std::unique_ptr<FontAtlas> fonts_;
  std::unique_ptr<Canvas> canvas_;
  std::unique_ptr<Rasterizer> rasterizer_;
};

}  // namespace hybridnav::render
