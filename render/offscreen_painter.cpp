#include "render/offscreen_painter.hpp"

#include "render/gl_context.hpp"

namespace hybridnav::render {

OffscreenPainter::OffscreenPainter(ImageSize size, const FontFiles& fonts, int msaa_samples) : size_(size) {
  validate_image_size(size_);
  fonts_ = std::make_unique<FontAtlas>(fonts);
  canvas_ = std::make_unique<Canvas>(*fonts_);
  rasterizer_ = std::make_unique<Rasterizer>(create_offscreen_gl_context(), msaa_samples);
  validate_image_size(size_, rasterizer_->max_image_side());
}

OffscreenPainter::~OffscreenPainter() = default;

Canvas& OffscreenPainter::begin() {
  canvas_->clear();
  return *canvas_;
}

void OffscreenPainter::finish(Color background, Image& out) {
  rasterizer_->rasterize(canvas_->draw_list(), *fonts_, size_, background, out);
}

}  // namespace hybridnav::render
