#pragma once
// Turns a DrawList into pixels with OpenGL: draws into a multisampled framebuffer object, resolves it
// into a single-sample one, reads it back and flips the rows so that row 0 is the top of the image.

#include "render/color.hpp"
#include "render/draw_list.hpp"
#include "render/font_atlas.hpp"
#include "render/gl_context.hpp"
#include "render/image.hpp"

#include <memory>
#include <string>

namespace hybridnav::render {

/// GL state for offscreen 2-D drawing: context, shader, buffers, glyph texture and framebuffers,
/// all kept between calls so that frame sequences are cheap. Not thread-safe.
class Rasterizer {
 public:
  /// Takes over a context; msaa_samples is clamped to the driver's maximum (0 or 1 disable MSAA).
  /// Throws std::runtime_error when a GL function, the shader or the framebuffer setup fails.
  explicit Rasterizer(std::unique_ptr<GlContext> context, int msaa_samples = 4);
  ~Rasterizer();
  Rasterizer(const Rasterizer&) = delete;
  Rasterizer& operator=(const Rasterizer&) = delete;

  /// Largest width or height (px) this driver can render: min(16384, GL_MAX_RENDERBUFFER_SIZE).
  int max_image_side() const;
  /// Samples per pixel actually used (1 when multisampling is off).
  int msaa_samples() const;
  /// GL_VERSION and GL_RENDERER of the context, e.g. "4.5 (Core Profile) Mesa 22.3.6 / llvmpipe".
  std::string gl_description() const;

  /// Draws the triangles (px, y down) over a `background` fill into `out`, resized to `size`;
  /// throws std::invalid_argument for a size outside 1..max_image_side() and std::runtime_error on GL errors.
  void rasterize(const DrawList& list, FontAtlas& atlas, ImageSize size, Color background, Image& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hybridnav::render
