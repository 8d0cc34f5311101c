#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>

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

TEST(Png, RoundTripIsLossless) {
  RgbaImage img;
  img.resize(37, 23);  // odd sizes: no row padding assumptions
  std::uint64_t seed = 42;
  for (auto& b : img.rgba) b = static_cast<std::uint8_t>(next(seed) & 0xff);
  for (int level : {1, 9}) {
    const std::string path = testing::TempDir() + "/roundtrip.png";
    write_png(path, img, level);
    EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));  // renamed into place
    const RgbaImage back = read_png(path);
    EXPECT_EQ(back.width, 37);
    EXPECT_EQ(back.height, 23);
    EXPECT_EQ(back.rgba, img.rgba);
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
