#include "render/image.hpp"

#include <stdexcept>
#include <string>

namespace hybridnav::render {

void validate_image_size(ImageSize size, int limit_px) {
  if (size.width < 1 || size.height < 1 || size.width > limit_px || size.height > limit_px) {
    throw std::invalid_argument("invalid image size " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                                " px: width and height must be between 1 and " + std::to_string(limit_px) + " px");
  }
}

Image Image::filled(ImageSize size, std::uint8_t r, std::uint8_t g, std::uint8_t b, std::uint8_t a) {
  validate_image_size(size);
  Image image;
  image.width = size.width;
  image.height = size.height;
  image.rgba.resize(static_cast<std::size_t>(size.width) * static_cast<std::size_t>(size.height) * 4);
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
    image.rgba[i] = r;
    image.rgba[i + 1] = g;
    image.rgba[i + 2] = b;
    image.rgba[i + 3] = a;
  }
  return image;
}

}  // namespace hybridnav::render
