#pragma once
// Colours: straight (not premultiplied) sRGB RGBA with components in [0, 1].

#include <cstdint>
#include <string_view>

namespace hybridnav::render {

/// An sRGB colour with straight alpha; every component in [0, 1] (values outside are clamped when drawn).
struct Color {
  float r{0.0F};
  float g{0.0F};
  float b{0.0F};
  float a{1.0F};

  /// Colour from 8-bit components (0..255 each).
  static constexpr Color rgb8(int red, int green, int blue, int alpha = 255) {
    return {static_cast<float>(red) / 255.0F, static_cast<float>(green) / 255.0F, static_cast<float>(blue) / 255.0F,
            static_cast<float>(alpha) / 255.0F};
  }
  /// Colour from "#rrggbb" or "#rrggbbaa" (the '#' is optional); throws std::invalid_argument otherwise.
  static Color from_hex(std::string_view hex);
  /// The same colour with alpha replaced (alpha in [0, 1]).
  constexpr Color with_alpha(float alpha) const { return {r, g, b, alpha}; }

  friend constexpr bool operator==(const Color&, const Color&) = default;
};

/// Linear blend in sRGB space: t = 0 gives a, t = 1 gives b (all four components).
constexpr Color mix(Color a, Color b, float t) {
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t, a.a + (b.a - a.a) * t};
}

/// Component c in [0, 1] as an 8-bit value, rounded and clamped.
std::uint8_t to_byte(float c);

/// Named colours used by the default styles.
namespace colors {
inline constexpr Color white{1.0F, 1.0F, 1.0F, 1.0F};
inline constexpr Color black{0.0F, 0.0F, 0.0F, 1.0F};
inline constexpr Color transparent{0.0F, 0.0F, 0.0F, 0.0F};
inline constexpr Color dark_gray = Color::rgb8(64, 64, 64);
inline constexpr Color gray = Color::rgb8(128, 128, 128);
inline constexpr Color light_gray = Color::rgb8(200, 200, 200);
/// The orange of the Robotarium GRITSbot shells, the default robot body colour.
inline constexpr Color robotarium_orange = Color::rgb8(242, 135, 34);
}  // namespace colors

}  // namespace hybridnav::render
