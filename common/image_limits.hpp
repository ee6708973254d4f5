#pragma once
// The sizes of pictures that can be drawn, defined once (render/, the scenario's snapshots
// section, `hybridnav render`, Python's snapshot(), the campaign plots).

namespace hybridnav::common {

/// Largest width or height of any picture (px); the GL driver may allow less.
inline constexpr int kMaxImageSidePx = 16384;
/// Smallest side of a drawn frame (px): twice its 16 px margin, plus 1.
inline constexpr int kMinFrameSidePx = 33;
/// Most pixels in one picture: beyond it an image and its multisampled buffers do not fit in memory.
inline constexpr long long kMaxImagePixels = 40'000'000;
/// The campaign plots' sizes (px): at least kMinPlotWidthPx x kMinPlotHeightPx, each side at most kMaxPlotSidePx.
inline constexpr int kMinPlotWidthPx = 200;
inline constexpr int kMinPlotHeightPx = 150;
inline constexpr int kMaxPlotSidePx = 8192;

/// Whether a width x height px frame can be drawn: each side in [kMinFrameSidePx,
/// kMaxImageSidePx] and at most kMaxImagePixels in all.
constexpr bool frame_size_fits(long long width_px, long long height_px) {
  return width_px >= kMinFrameSidePx && height_px >= kMinFrameSidePx && width_px <= kMaxImageSidePx &&
         height_px <= kMaxImageSidePx && width_px * height_px <= kMaxImagePixels;
}

}  // namespace hybridnav::common
