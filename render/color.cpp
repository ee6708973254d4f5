#include "render/color.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hybridnav::render {

namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

Color Color::from_hex(std::string_view hex) {
  const std::string original(hex);
  if (!hex.empty() && hex.front() == '#') hex.remove_prefix(1);
  if (hex.size() != 6 && hex.size() != 8) {
    throw std::invalid_argument("invalid colour '" + original + "': expected #rrggbb or #rrggbbaa");
  }
  int bytes[4] = {0, 0, 0, 255};
  for (std::size_t i = 0; i < hex.size() / 2; ++i) {
    const int hi = hex_digit(hex[2 * i]);
    const int lo = hex_digit(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) {
      throw std::invalid_argument("invalid colour '" + original + "': not a hexadecimal digit");
    }
    bytes[i] = hi * 16 + lo;
  }
  return rgb8(bytes[0], bytes[1], bytes[2], bytes[3]);
}

std::uint8_t to_byte(float c) {
  const float clamped = std::clamp(std::isnan(c) ? 0.0F : c, 0.0F, 1.0F);
  return static_cast<std::uint8_t>(std::lround(clamped * 255.0F));
}

}  // namespace hybridnav::render
