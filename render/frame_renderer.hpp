#pragma once
// Renders Frame descriptions in the Robotarium style: top-down orthographic view, white background,
// black arena border, orange GRITSbots to scale with wheels, LED, heading marker and number label.

#include "render/canvas.hpp"
#include "render/font_atlas.hpp"
#include "render/frame.hpp"
#include "render/image.hpp"
#include "render/offscreen_painter.hpp"
#include "render/view_transform.hpp"

#include <memory>
#include <string>

namespace hybridnav::render {

/// Look of a frame; sizes in screen pixels.
struct FrameStyle {
  double margin_px{16.0};           ///< least white space between the arena and the image edge (px)
  Color background{colors::white};  ///< letterbox colour outside the arena
  Color arena_fill{colors::white};
  Color border_color{colors::black};
  double border_width_px{2.5};  ///< arena border line width (px), centred on the arena edge
  double grid_spacing_m{0.0};   ///< faint grid every this many metres; 0 = no grid (m)
  Color grid_color{Color::rgb8(235, 235, 235)};
  double robot_label_size_px{15.0};  ///< robot number font size (px, bold)
  double caption_size_px{20.0};      ///< caption font size (px)
  double legend_size_px{15.0};       ///< legend, scale bar and note font size (px)
  Color caption_color{Color::rgb8(20, 20, 20)};
  int msaa_samples{4};  ///< multisample antialiasing samples per pixel (1 = off)
  FontFiles fonts{};
};

/// Height of the band below the arena for the frame's caption, scale bar and legend in an image of
/// width x height px (0 when the frame has neither legend nor scale bar).
double legend_band_px(Canvas& canvas, const Frame& frame, const FrameStyle& style, int width, int height);

/// Appends the drawing of `frame` to `canvas` (px via `view`); pure geometry, no GL. Throws
/// std::out_of_range when a formation link names a robot the frame does not have.
void draw_frame(Canvas& canvas, const Frame& frame, const ViewTransform& view, const FrameStyle& style);

/// Accent colour of robot `index` in `frame`: its accent_color if set, else robot_color(index).
Color robot_accent(const Frame& frame, std::size_t index);

/// Renders frames of one fixed size with one GL context; reuse it for sequences. Not thread-safe.
class FrameRenderer {
 public:
  /// Sets up the context, shader and fonts for images of `size` (px, default 1280x800); throws
  /// std::invalid_argument for a size outside 1..16384 px or beyond the driver's renderbuffer limit,
  /// std::runtime_error when the GL context or a font cannot be created.
  explicit FrameRenderer(ImageSize size = {}, FrameStyle style = {});
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  /// The picture of `frame` (RGBA8, rows top to bottom).
  Image render(const Frame& frame);
  /// Like render(), reusing `out`'s memory (cheapest for long sequences).
  void render_into(const Frame& frame, Image& out);
  /// Where world points of a frame with these view bounds land in this renderer's images.
  ViewTransform view_transform(const WorldBounds& view) const;
  /// Where world points of `frame` land (room kept for its legend band; in small images the
  /// legend entries, then the band, are left out so that the arena keeps 60 % of the height).
  ViewTransform view_transform(const Frame& frame);

  /// Size of every rendered image (px).
  ImageSize size() const { return size_; }
  /// The style frames are drawn with.
  const FrameStyle& style() const { return style_; }
  /// GL version and renderer strings, for logs.
  std::string gl_description() const;

 private:
  const Frame& fitted(const Frame& frame);

  ImageSize size_{};
  FrameStyle style_;
  Frame fitted_{};  // a copy of the frame with less legend, for small images
  std::unique_ptr<OffscreenPainter> painter_;
};

}  // namespace hybridnav::render
