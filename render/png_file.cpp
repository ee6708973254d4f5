#include "render/png_file.hpp"

#include "common/file_output.hpp"

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace hybridnav::render {

namespace {

// libpng reports errors through longjmp; these plain structs carry state across it.
struct PngWriteState {
  std::vector<std::uint8_t>* out{nullptr};
  char message[256]{};
};

void on_png_error(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngWriteState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s", message);
  png_longjmp(png, 1);
}

void on_png_warning(png_structp, png_const_charp) {}

void on_png_write(png_structp png, png_bytep data, png_size_t length) {
  auto* state = static_cast<PngWriteState*>(png_get_io_ptr(png));
  try {
    state->out->insert(state->out->end(), data, data + length);
  } catch (...) {
    png_error(png, "out of memory while encoding");
  }
}

void on_png_flush(png_structp) {}

bool is_opaque(const Image& image) {
  for (std::size_t i = 3; i < image.rgba.size(); i += 4) {
    if (image.rgba[i] != 255) return false;
  }
  return true;
}

// Runs the libpng calls; only trivially destructible locals live here because of setjmp.
bool encode_rows(png_structp png, png_infop info, const Image& image, bool opaque, int zlib_level, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               opaque ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, zlib_level);
  // One fixed filter for deterministic output. On our flat-colour figures "none" was both the fastest
  // and the smallest (1280x800 frame at level 1: none 5.1 ms / 44 kB, up 6.1 ms / 53 kB, adaptive 31 ms / 53 kB).
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  png_write_info(png, info);
  if (opaque) png_set_filler(png, 0, PNG_FILLER_AFTER);  // rows stay RGBA; the 4th byte is dropped
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  return true;
}

}  // namespace

std::vector<std::uint8_t> encode_png(const Image& image, int zlib_level) {
  if (zlib_level < 0 || zlib_level > 9) {
    throw std::invalid_argument("invalid PNG zlib level " + std::to_string(zlib_level) + ": must be 0..9");
  }
  validate_image_size(image.size());
  const std::size_t expected = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4;
  if (image.rgba.size() != expected) {
    throw std::invalid_argument("cannot encode PNG: image holds " + std::to_string(image.rgba.size()) +
                                " bytes, expected " + std::to_string(expected) + " for " + std::to_string(image.width) +
                                "x" + std::to_string(image.height) + " RGBA8");
  }
  std::vector<std::uint8_t> out;
  out.reserve(expected / 8 + 1024);
  PngWriteState state;
  state.out = &out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, on_png_error, on_png_warning);
  if (png == nullptr) throw std::runtime_error("cannot encode PNG: png_create_write_struct failed");
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    throw std::runtime_error("cannot encode PNG: png_create_info_struct failed");
  }
  png_set_write_fn(png, &state, on_png_write, on_png_flush);
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  for (int y = 0; y < image.height; ++y) {
    rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(image.pixel(0, y));
  }
  const bool ok = encode_rows(png, info, image, is_opaque(image), zlib_level, rows.data());
  png_destroy_write_struct(&png, &info);
  if (!ok) throw std::runtime_error(std::string("cannot encode PNG: ") + state.message);
  return out;
}

void write_png(const std::string& path, const Image& image, int zlib_level) {
  const std::vector<std::uint8_t> bytes = encode_png(image, zlib_level);
  // Whole or not at all: a full disk never leaves a truncated PNG behind.
  common::write_file_atomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

Image read_png(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&png, path.c_str()) == 0) {
    const std::string reason = png.message;
    png_image_free(&png);
    if (std::FILE* probe = std::fopen(path.c_str(), "rb"); probe == nullptr) {
      throw std::runtime_error("cannot read " + path + ": " + std::strerror(errno));
    } else {
      std::fclose(probe);
    }
    throw std::runtime_error("cannot read " + path + ": " + reason);
  }
  png.format = PNG_FORMAT_RGBA;
  Image image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.rgba.resize(PNG_IMAGE_SIZE(png));
  if (png_image_finish_read(&png, nullptr, image.rgba.data(), 0, nullptr) == 0) {
    const std::string reason = png.message;
    png_image_free(&png);
    throw std::runtime_error("cannot read " + path + ": " + reason);
  }
  return image;
}

}  // namespace hybridnav::render
