// Depth frames as 16-bit PNG (run --depth, run.mcap's /depth channels): millimetres survive the
// file exactly, and the metre-to-millimetre conversion rounds, keeps 0 as "no return" and clamps.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <random>
#include <vector>

#include "cmasim/perception/depth_png.hpp"

namespace cmasim::perception {
namespace {

TEST(DepthPng, MillimetresRoundTripExactly) {
  const int w = 640, h = 480;
  std::vector<std::uint16_t> mm(static_cast<std::size_t>(w) * h);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> any(0, 65535);
  for (std::size_t i = 0; i < mm.size(); ++i) {
    // Smooth depth with no-return holes, the extremes, and noise: every kind of row.
    const int y = static_cast<int>(i) / w;
    mm[i] = y < 100   ? static_cast<std::uint16_t>(2100 + (i % 7))
            : y < 200 ? static_cast<std::uint16_t>(any(rng))
            : y < 300 ? static_cast<std::uint16_t>((i % 13) == 0 ? 0 : 1940)
                      : static_cast<std::uint16_t>(i % 2 ? 65535 : 0);
  }
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / "cmasim_depth_png";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::vector<std::uint8_t> buffer;
  write_png16(OutputDir::open(dir.string()), "000000.png", w, h, mm.data(), buffer);
  ASSERT_FALSE(std::filesystem::exists(dir / "000000.png.tmp"));
  int rw = 0, rh = 0;
  const std::vector<std::uint16_t> back = read_png16((dir / "000000.png").string(), rw, rh);
  EXPECT_EQ(rw, w);
  EXPECT_EQ(rh, h);
  EXPECT_EQ(back, mm);
  // The file is the encoded buffer, byte for byte.
  EXPECT_EQ(static_cast<std::uintmax_t>(buffer.size()),
            std::filesystem::file_size(dir / "000000.png"));
  std::filesystem::remove_all(dir);
}

TEST(DepthPng, MetresBecomeRoundedClampedMillimetres) {
  const std::vector<float> z = {0.0f, 2.1f, 0.8004f, 0.8006f, 70.0f, -1.0f};
  std::vector<std::uint16_t> mm(z.size());
  depth_to_mm(z, mm);
  EXPECT_EQ(mm[0], 0);  // no return stays 0
  EXPECT_EQ(mm[1], 2100);
  EXPECT_EQ(mm[2], 800);  // rounded to the nearest millimetre
  EXPECT_EQ(mm[3], 801);
  EXPECT_EQ(mm[4], 65535);  // clamped to the format's range
  EXPECT_EQ(mm[5], 0);      // nothing negative is a return
}

// The preview an ordinary viewer shows (issue 25: the 16-bit frames look black): 8-bit RGB,
// near red, far dark blue, no return black, and a file whose header says 8-bit RGB.
TEST(DepthPng, ThePreviewIsFalseColourIn8BitRgb) {
  const std::vector<std::uint16_t> mm = {0, 800, 2400, 4000, 9000};
  std::vector<std::uint8_t> rgb(3 * mm.size());
  depth_preview_rgb(mm, 0.8, 4.0, rgb);
  const auto px = [&](int i) {
    return std::array<int, 3>{rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]};
  };
  EXPECT_EQ(px(0), (std::array<int, 3>{0, 0, 0}));  // no return
  EXPECT_GT(px(1)[0], 100);                         // 0.8 m: dark red
  EXPECT_LT(px(1)[2], 30);
  EXPECT_GT(px(2)[1], 150);            // 2.4 m: the green middle
  EXPECT_GT(px(3)[2], px(3)[0] + 20);  // 4.0 m: dark blue
  EXPECT_EQ(px(4), px(3));             // beyond the range: as far as it goes
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / "cmasim_depth_preview";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::vector<std::uint16_t> frame(64 * 48, 2000);
  std::vector<std::uint8_t> scratch, buffer;
  write_depth_preview(OutputDir::open(dir.string()), "preview.png", 64, 48, frame.data(), 0.8, 4.0,
                      scratch, buffer);
  ASSERT_GE(buffer.size(), 26u);
  EXPECT_EQ(buffer[24], 8);  // IHDR bit depth
  EXPECT_EQ(buffer[25], 2);  // IHDR colour type: RGB
  EXPECT_EQ(static_cast<std::uintmax_t>(buffer.size()),
            std::filesystem::file_size(dir / "preview.png"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cmasim::perception
