#pragma once
// Text glyphs rasterised with FreeType into one 8-bit coverage bitmap (the glyph atlas), which the
// rasterizer uploads as a texture. Glyphs are added on first use and kept; the atlas grows downward.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace hybridnav::render {

/// The two faces render/ uses.
enum class FontWeight { Regular, Bold };

/// Font files for the two faces; defaults are the DejaVu fonts of Debian's fonts-dejavu-core.
struct FontFiles {
  std::string regular{"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"};
  std::string bold{"/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf"};
};

/// One rasterised glyph: its rectangle in the atlas and its placement relative to the pen (px, y down).
struct Glyph {
  int atlas_x{0};       ///< left column of the bitmap in the atlas
  int atlas_y{0};       ///< top row of the bitmap in the atlas
  int width{0};         ///< bitmap width (px)
  int height{0};        ///< bitmap height (px)
  int bearing_x{0};     ///< bitmap left edge minus pen x (px)
  int bearing_y{0};     ///< baseline minus bitmap top edge (px, positive above the baseline)
  double advance{0.0};  ///< pen advance (px)
};

/// Vertical metrics of a face at one size (px).
struct FontMetrics {
  double ascender{0.0};     ///< baseline to the top of tall glyphs (px, positive)
  double descender{0.0};    ///< baseline to the bottom of descenders (px, positive)
  double line_height{0.0};  ///< baseline-to-baseline distance (px)
};

/// FreeType faces plus the glyph atlas bitmap; not thread-safe.
class FontAtlas {
 public:
  /// Opens both font files; throws std::runtime_error "cannot load font <path>: <reason>" if one is missing.
  explicit FontAtlas(const FontFiles& files = {});
  ~FontAtlas();
  FontAtlas(const FontAtlas&) = delete;
  FontAtlas& operator=(const FontAtlas&) = delete;

  /// The glyph of a Unicode code point at a pixel size (rounded, clamped to 4..256 px), rasterising it if new.
  const Glyph& glyph(FontWeight weight, double size_px, char32_t codepoint);
  /// Face metrics at a pixel size (px).
  FontMetrics metrics(FontWeight weight, double size_px);
  /// Kerning between two code points at a pixel size (px, added to the pen advance; usually <= 0).
  double kerning(FontWeight weight, double size_px, char32_t left, char32_t right);

  /// Atlas bitmap width (px).
  int width() const { return width_; }
  /// Atlas bitmap height (px); grows when glyphs are added.
  int height() const { return height_; }
  /// Coverage bytes, row 0 at the top, width() bytes per row.
  const std::vector<std::uint8_t>& pixels() const { return pixels_; }
  /// Incremented whenever pixels() changes (so the rasterizer knows when to re-upload).
  std::uint64_t revision() const { return revision_; }

 private:
  struct Faces;
  int face_size(FontWeight weight, double size_px);
  std::unique_ptr<Faces> faces_;
  std::unordered_map<std::uint64_t, Glyph> glyphs_;
  std::vector<std::uint8_t> pixels_{};
  int width_{1024};
  int height_{256};
  int shelf_x_{0};
  int shelf_y_{0};
  int shelf_height_{0};
  std::uint64_t revision_{1};
};

/// Decodes UTF-8 into code points; invalid bytes become U+FFFD.
std::u32string decode_utf8(std::string_view text);

}  // namespace hybridnav::render
