#pragma once
// Helpers shared by the render tests: pixel predicates and a per-process scratch folder.

#include "render/image.hpp"

#include <unistd.h>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace hybridnav::render::test {

/// True when pixel (x, y) is within tol of the RGB value on every channel.
inline bool pixel_near(const Image& image, int x, int y, int r, int g, int b, int tol) {
  const std::uint8_t* p = image.pixel(x, y);
  return std::abs(p[0] - r) <= tol && std::abs(p[1] - g) <= tol && std::abs(p[2] - b) <= tol;
}

/// True when every channel of pixel (x, y) is below `level` (0..255).
inline bool pixel_dark(const Image& image, int x, int y, int level = 100) {
  const std::uint8_t* p = image.pixel(x, y);
  return p[0] < level && p[1] < level && p[2] < level;
}

inline bool pixel_white(const Image& image, int x, int y) { return pixel_near(image, x, y, 255, 255, 255, 2); }

/// Number of dark pixels in [x0, x1) x [y0, y1) (px).
inline int count_dark(const Image& image, int x0, int y0, int x1, int y1, int level = 100) {
  int n = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      if (image.contains(x, y) && pixel_dark(image, x, y, level)) ++n;
    }
  }
  return n;
}

/// A fresh folder for this test process under the system temp dir, removed by the destructor.
struct ScratchDir {
  std::filesystem::path path;
  ScratchDir() {
    path = std::filesystem::temp_directory_path() / ("hybridnav-render-test-" + std::to_string(::getpid()));
    std::filesystem::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

}  // namespace hybridnav::render::test
