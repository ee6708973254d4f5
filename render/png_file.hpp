#pragma once
// PNG encoding and decoding with libpng. Output is deterministic: no timestamps or text chunks,
// fixed filter and zlib settings, so the same image always gives the same bytes.

#include "render/image.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace hybridnav::render {

/// The image encoded as PNG bytes: 8-bit RGB when every alpha is 255, else RGBA; zlib_level in 0..9.
std::vector<std::uint8_t> encode_png(const Image& image, int zlib_level = 1);

/// Writes the image as a PNG file (see encode_png), whole or not at all (a temporary file, fsynced,
/// renamed); throws common::OutputError "cannot write <path>: <reason> (ENOSPC)".
void write_png(const std::string& path, const Image& image, int zlib_level = 1);

/// Reads a PNG file of any colour type into RGBA8 rows top to bottom; throws std::runtime_error on failure.
Image read_png(const std::string& path);

}  // namespace hybridnav::render
