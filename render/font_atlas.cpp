#include "render/font_atlas.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace hybridnav::render {

namespace {

constexpr int min_font_px = 4;
constexpr int max_font_px = 256;
constexpr int max_atlas_height = 8192;
constexpr int padding = 1;  // empty texels between glyphs, so that bilinear sampling never bleeds

std::string freetype_error(FT_Error error) {
  const char* text = FT_Error_String(error);
  if (text != nullptr) return text;
  return "FreeType error " + std::to_string(error);
}

}  // namespace

struct FontAtlas::Faces {
  FT_Library library{nullptr};
  FT_Face face[2]{nullptr, nullptr};
  int current_size[2]{0, 0};

  ~Faces() {
    for (FT_Face f : face) {
      if (f != nullptr) FT_Done_Face(f);
    }
    if (library != nullptr) FT_Done_FreeType(library);
  }
};

FontAtlas::FontAtlas(const FontFiles& files) : faces_(std::make_unique<Faces>()) {
  if (const FT_Error error = FT_Init_FreeType(&faces_->library); error != 0) {
    throw std::runtime_error("cannot initialise FreeType: " + freetype_error(error));
  }
  const std::string* paths[2] = {&files.regular, &files.bold};
  for (int i = 0; i < 2; ++i) {
    if (std::FILE* probe = std::fopen(paths[i]->c_str(), "rb"); probe == nullptr) {
      throw std::runtime_error("cannot load font " + *paths[i] +
                               ": file not found or not readable (install fonts-dejavu-core)");
    } else {
      std::fclose(probe);
    }
    if (const FT_Error error = FT_New_Face(faces_->library, paths[i]->c_str(), 0, &faces_->face[i]); error != 0) {
      throw std::runtime_error("cannot load font " + *paths[i] + ": " + freetype_error(error));
    }
    if (FT_IS_SCALABLE(faces_->face[i]) == 0) {
      throw std::runtime_error("cannot load font " + *paths[i] + ": not a scalable (outline) font");
    }
  }
  pixels_.assign(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_), 0);
}

FontAtlas::~FontAtlas() = default;

int FontAtlas::face_size(FontWeight weight, double size_px) {
  const int index = weight == FontWeight::Bold ? 1 : 0;
  const int size =
      std::clamp(static_cast<int>(std::lround(std::isfinite(size_px) ? size_px : 12.0)), min_font_px, max_font_px);
  if (faces_->current_size[index] != size) {
    if (const FT_Error error = FT_Set_Pixel_Sizes(faces_->face[index], 0, static_cast<FT_UInt>(size)); error != 0) {
      throw std::runtime_error("cannot set font size " + std::to_string(size) + " px: " + freetype_error(error));
    }
    faces_->current_size[index] = size;
  }
  return size;
}

const Glyph& FontAtlas::glyph(FontWeight weight, double size_px, char32_t codepoint) {
  const int index = weight == FontWeight::Bold ? 1 : 0;
  const int size =
      std::clamp(static_cast<int>(std::lround(std::isfinite(size_px) ? size_px : 12.0)), min_font_px, max_font_px);
  const std::uint64_t key = (static_cast<std::uint64_t>(index) << 40) | (static_cast<std::uint64_t>(size) << 21) |
                            static_cast<std::uint64_t>(codepoint & 0x1FFFFFU);
  if (auto found = glyphs_.find(key); found != glyphs_.end()) return found->second;

  face_size(weight, size);
  FT_Face face = faces_->face[index];
  if (const FT_Error error = FT_Load_Char(face, codepoint, FT_LOAD_RENDER | FT_LOAD_TARGET_LIGHT); error != 0) {
    throw std::runtime_error("cannot rasterise glyph U+" + std::to_string(static_cast<unsigned>(codepoint)) + ": " +
                             freetype_error(error));
  }
  const FT_Bitmap& bitmap = face->glyph->bitmap;
  Glyph g;
  g.width = static_cast<int>(bitmap.width);
  g.height = static_cast<int>(bitmap.rows);
  g.bearing_x = face->glyph->bitmap_left;
  g.bearing_y = face->glyph->bitmap_top;
  g.advance = static_cast<double>(face->glyph->advance.x) / 64.0;

  if (g.width > 0 && g.height > 0) {
    if (g.width + padding > width_) throw std::runtime_error("glyph too wide for the atlas");
    if (shelf_x_ + g.width + padding > width_) {  // start a new shelf
      shelf_y_ += shelf_height_;
      shelf_x_ = 0;
      shelf_height_ = 0;
    }
    while (shelf_y_ + g.height + padding > height_) {  // grow downward; existing rows stay put
      if (height_ * 2 > max_atlas_height) {
        throw std::runtime_error("glyph atlas full (" + std::to_string(glyphs_.size()) +
                                 " glyphs): too many distinct characters or font sizes");
      }
      height_ *= 2;
      pixels_.resize(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_), 0);
    }
    g.atlas_x = shelf_x_;
    g.atlas_y = shelf_y_;
    for (int row = 0; row < g.height; ++row) {
      const std::uint8_t* src = bitmap.buffer + static_cast<std::ptrdiff_t>(row) * bitmap.pitch;
      std::uint8_t* dst = pixels_.data() +
                          static_cast<std::size_t>(g.atlas_y + row) * static_cast<std::size_t>(width_) +
                          static_cast<std::size_t>(g.atlas_x);
      std::copy(src, src + g.width, dst);
    }
    shelf_x_ += g.width + padding;
    shelf_height_ = std::max(shelf_height_, g.height + padding);
    ++revision_;
  }
  return glyphs_.emplace(key, g).first->second;
}

FontMetrics FontAtlas::metrics(FontWeight weight, double size_px) {
  face_size(weight, size_px);
  const FT_Size_Metrics& m = faces_->face[weight == FontWeight::Bold ? 1 : 0]->size->metrics;
  return {static_cast<double>(m.ascender) / 64.0, static_cast<double>(-m.descender) / 64.0,
          static_cast<double>(m.height) / 64.0};
}

double FontAtlas::kerning(FontWeight weight, double size_px, char32_t left, char32_t right) {
  const int index = weight == FontWeight::Bold ? 1 : 0;
  FT_Face face = faces_->face[index];
  if (!FT_HAS_KERNING(face)) return 0.0;
  face_size(weight, size_px);
  FT_Vector delta{0, 0};
  if (FT_Get_Kerning(face, FT_Get_Char_Index(face, left), FT_Get_Char_Index(face, right), FT_KERNING_DEFAULT, &delta) !=
      0) {
    return 0.0;
  }
  return static_cast<double>(delta.x) / 64.0;
}

std::u32string decode_utf8(std::string_view text) {
  std::u32string out;
  out.reserve(text.size());
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    int extra = 0;
    char32_t cp = 0;
    if (c < 0x80) {
      cp = c;
    } else if ((c & 0xE0U) == 0xC0U) {
      extra = 1;
      cp = c & 0x1FU;
    } else if ((c & 0xF0U) == 0xE0U) {
      extra = 2;
      cp = c & 0x0FU;
    } else if ((c & 0xF8U) == 0xF0U) {
      extra = 3;
      cp = c & 0x07U;
    } else {
      out.push_back(U'\uFFFD');
      ++i;
      continue;
    }
    bool valid = i + static_cast<std::size_t>(extra) < text.size();  // all continuation bytes present
    for (int k = 1; valid && k <= extra; ++k) {
      const auto next = static_cast<unsigned char>(text[i + static_cast<std::size_t>(k)]);
      if ((next & 0xC0U) != 0x80U) {
        valid = false;
      } else {
        cp = (cp << 6) | (next & 0x3FU);
      }
    }
    if (!valid) {
      out.push_back(U'\uFFFD');
      ++i;
      continue;
    }
    out.push_back(cp);
    i += static_cast<std::size_t>(extra) + 1;
  }
  return out;
}

}  // namespace hybridnav::render
