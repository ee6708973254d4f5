#include "render/png_file.hpp"

#include "render_test_support.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <iterator>
#include <stdexcept>

using namespace hybridnav::render;
using hybridnav::render::test::ScratchDir;

namespace {

Image gradient(int w, int h, bool translucent) {
  Image image = Image::filled({w, h}, 0, 0, 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = image.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(x * 255 / (w - 1));
      p[1] = static_cast<std::uint8_t>(y * 255 / (h - 1));
      p[2] = static_cast<std::uint8_t>((x + y) % 256);
      p[3] = translucent ? static_cast<std::uint8_t>(x % 256) : 255;
    }
  }
  return image;
}

std::vector<unsigned char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::uint32_t be32(const std::vector<unsigned char>& b, std::size_t at) {
  return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) | (std::uint32_t{b[at + 2]} << 8) | b[at + 3];
}

}  // namespace

TEST_CASE("PNG round trip keeps every pixel, opaque and translucent", "[render][png]") {
  ScratchDir dir;
  for (const bool translucent : {false, true}) {
    const Image original = gradient(37, 23, translucent);
    const std::string path = dir.file(translucent ? "rgba.png" : "rgb.png");
    write_png(path, original);
    const Image back = read_png(path);
    REQUIRE(back.width == 37);
    REQUIRE(back.height == 23);
    CHECK(back.rgba == original.rgba);
    // IHDR colour type (byte 25): 2 = RGB for opaque images, 6 = RGBA otherwise.
    const auto bytes = file_bytes(path);
    REQUIRE(bytes.size() > 33);
    CHECK(bytes[25] == (translucent ? 6 : 2));
  }
}

TEST_CASE("PNG header carries the image size and no timestamp", "[render][png]") {
  ScratchDir dir;
  const std::string path = dir.file("size.png");
  write_png(path, gradient(333, 211, false));
  const auto bytes = file_bytes(path);
  REQUIRE(bytes.size() > 33);
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  CHECK(std::equal(std::begin(signature), std::end(signature), bytes.begin()));
  CHECK(std::string(bytes.begin() + 12, bytes.begin() + 16) == "IHDR");
  CHECK(be32(bytes, 16) == 333);
  CHECK(be32(bytes, 20) == 211);
  const std::string all(bytes.begin(), bytes.end());
  CHECK(all.find("tIME") == std::string::npos);
}

TEST_CASE("PNG encoding is deterministic and the zlib level matters", "[render][png]") {
  const Image image = gradient(200, 120, false);
  CHECK(encode_png(image, 1) == encode_png(image, 1));
  CHECK(encode_png(image, 0).size() > encode_png(image, 9).size());
  CHECK_THROWS_WITH(encode_png(image, 10), Catch::Contains("zlib level 10"));
}

TEST_CASE("PNG errors name the file and the reason", "[render][png][errors]") {
  const Image image = gradient(8, 8, false);
  CHECK_THROWS_WITH(write_png("/nonexistent-hybridnav-dir/out/frame.png", image),
                    "cannot write /nonexistent-hybridnav-dir/out/frame.png: No such file or directory (ENOENT)");
  CHECK_THROWS_AS(read_png("/nonexistent-hybridnav-dir/in.png"), std::runtime_error);
  CHECK_THROWS_WITH(read_png("/nonexistent-hybridnav-dir/in.png"), Catch::Contains("No such file or directory"));
  Image broken = image;
  broken.rgba.resize(10);
  CHECK_THROWS_WITH(encode_png(broken), Catch::Contains("expected 256"));
  ScratchDir dir;
  const std::string not_png = dir.file("not.png");
  std::ofstream(not_png) << "hello";
  CHECK_THROWS_WITH(read_png(not_png), Catch::StartsWith("cannot read " + not_png));
}
