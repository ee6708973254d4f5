#include "render/palette.hpp"

#include <array>

namespace hybridnav::render {

Color robot_color(std::size_t index) {
  // Tableau-10 without its orange (the robots are orange), plus navy: all legible on white.
  static constexpr std::array<Color, robot_palette_size> palette{
      Color::rgb8(31, 119, 180),   // blue
      Color::rgb8(214, 39, 40),    // red
      Color::rgb8(44, 160, 44),    // green
      Color::rgb8(148, 103, 189),  // purple
      Color::rgb8(140, 86, 75),    // brown
      Color::rgb8(227, 119, 194),  // pink
      Color::rgb8(23, 190, 207),   // cyan
      Color::rgb8(188, 189, 34),   // olive
      Color::rgb8(127, 127, 127),  // grey
      Color::rgb8(57, 59, 121),    // navy
  };
  return palette[index % palette.size()];
}

Color faded(Color c, float amount) {
  const Color toward = mix(c, colors::white, amount);
  return toward.with_alpha(c.a);
}

}  // namespace hybridnav::render
