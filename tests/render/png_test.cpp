#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "cmasim/render/png_io.hpp"
#include "cmasim/render/render_error.hpp"

namespace cmasim::render {
namespace {

// splitmix64: an explicit, portable generator for test data.
std::uint64_t next(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Files are RGB (every image here is opaque): colour survives exactly, alpha reads back as 255.
TEST(Png, RoundTripIsLosslessInRgb) {
  RgbaImage img;
  img.resize(37, 23);  // odd sizes: no row padding assumptions
  std::uint64_t seed = 42;
  for (auto& b : img.rgba) b = static_cast<std::uint8_t>(next(seed) & 0xff);
  RgbaImage opaque = img;
  for (std::size_t i = 3; i < opaque.rgba.size(); i += 4) opaque.rgba[i] = 255;
  for (int level : {1, 9}) {
    const std::string path = testing::TempDir() + "/roundtrip.png";
    write_png(path, img, level);
    EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));  // renamed into place
    const RgbaImage back = read_png(path);
    EXPECT_EQ(back.width, 37);
    EXPECT_EQ(back.height, 23);
    EXPECT_EQ(back.rgba, opaque.rgba);
    // IHDR's colour type (byte 25 of the file) is 2: truecolour without alpha.
    std::ifstream f(path, std::ios::binary);
    char head[26] = {};
    f.read(head, sizeof head);
    EXPECT_EQ(head[25], 2);
    // In memory, the same bytes.
    const std::vector<std::uint8_t> mem = encode_png(img.width, img.height, img.rgba.data(), level);
    std::ifstream again(path, std::ios::binary);
    const std::vector<std::uint8_t> file((std::istreambuf_iterator<char>(again)),
                                         std::istreambuf_iterator<char>());
    EXPECT_EQ(mem, file);
  }
}

TEST(Png, ErrorsAreReported) {
  RgbaImage img;
  img.resize(4, 4);
  EXPECT_THROW(write_png("/nonexistent-dir/x.png", img), RenderError);
  RgbaImage empty;
  EXPECT_THROW(write_png(testing::TempDir() + "/empty.png", empty), RenderError);
  EXPECT_THROW(read_png("/nonexistent-dir/x.png"), RenderError);
  const std::string junk = testing::TempDir() + "/junk.png";
  std::ofstream(junk) << "this is not a png";
  EXPECT_THROW(read_png(junk), RenderError);
}

}  // namespace
}  // namespace cmasim::render
