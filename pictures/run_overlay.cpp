#include "pictures/run_overlay.hpp"

namespace hybridnav::pictures {

namespace r = hybridnav::render;

r::Frame overlay_frame(const RunPictures& base, const std::vector<const RunPictures*>& others,
                       const std::vector<std::string>& labels) {
  r::Frame f = base.overview();
  static const r::Color palette[] = {r::colors::black, r::Color::rgb8(0, 90, 200), r::Color::rgb8(200, 0, 120),
                                     r::Color::rgb8(0, 140, 70)};
  const double k = base.style().scale;
  for (std::size_t o = 0; o < others.size(); ++o) {
    const RunPictures& other = *others[o];
    if (other.log().robot_count != base.log().robot_count) {
      throw PictureInputError(other.log().dir.string() + " has " + std::to_string(other.log().robot_count) +
                              " robots, " + base.log().dir.string() + " " + std::to_string(base.log().robot_count) +
                              ": only runs of one scenario are drawn over each other");
    }
    const r::Color color = palette[o % std::size(palette)];
    for (r::Trail t : other.overview().trails) {
      t.color = color;
      t.width_px = 1.2 * k;
      f.trails.push_back(std::move(t));
    }
    r::LegendItem item;
    item.symbol = r::LegendItem::Symbol::Line;
    item.text = o < labels.size() ? labels[o] : other.log().dir.filename().string();
    item.color = color;
    item.width_px = 1.2 * k;
    f.legend.push_back(item);
  }
  return f;
}

}  // namespace hybridnav::pictures
