// The raster primitives and PNG writer behind verify.png / example.png.
#include <gtest/gtest.h>
#include <png.h>

#include <cstdio>
#include <filesystem>

#include "verify_plot.hpp"

namespace cmasim::cli {
namespace {

constexpr Rgb kW{255, 255, 255}, kR{255, 0, 0};

TEST(Canvas, PrimitivesCoverTheExpectedPixels) {
  Canvas c(40, 30, kW);
  c.fill_rect(2, 3, 4, 5, kR);
  EXPECT_EQ(c.get(2, 3), kR);
  EXPECT_EQ(c.get(4, 5), kR);
  EXPECT_EQ(c.get(5, 5), kW);
  c.line(10, 10.5, 30, 10.5, kR);  // horizontal, one pixel wide
  EXPECT_EQ(c.get(10, 10), kR);
  EXPECT_EQ(c.get(30, 10), kR);
  EXPECT_EQ(c.get(20, 11), kW);
  c.disc(20, 20, 3, kR);
  EXPECT_EQ(c.get(20, 20), kR);
  EXPECT_EQ(c.get(24, 20), kW);
  c.fill_polygon({{30, 20}, {38, 20}, {38, 28}}, kR);  // triangle below the diagonal
  EXPECT_EQ(c.get(37, 21), kR);
  EXPECT_EQ(c.get(31, 27), kW);
  c.set(-1, 100, kR);  // outside: ignored
}

TEST(Canvas, TextDrawsTheGlyphBitmaps) {
  Canvas c(20, 10, kW);
  c.text(0, 0, "1", kR);
  // '1' is 0x04,0x0C,0x04,...,0x0E: column 2 is set in every row, column 0 only in the last.
  for (int row = 0; row < 7; ++row) EXPECT_EQ(c.get(2, row), kR) << row;
  EXPECT_EQ(c.get(0, 0), kW);
  EXPECT_EQ(c.get(1, 6), kR);
  EXPECT_EQ(Canvas::text_width("abc", 2), 36);
}

TEST(WritePng, WritesAReadablePngAtomically) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "cmasim_verify_plot_test.png").string();
  Canvas c(7, 5, kW);
  c.set(3, 2, kR);
  std::string error;
  ASSERT_TRUE(write_png(path, c, error)) << error;
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  FILE* f = std::fopen(path.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  ASSERT_EQ(setjmp(png_jmpbuf(png)), 0);
  png_init_io(png, f);
  png_read_info(png, info);
  EXPECT_EQ(png_get_image_width(png, info), 7u);
  EXPECT_EQ(png_get_image_height(png, info), 5u);
  std::vector<png_byte> row(png_get_rowbytes(png, info));
  for (int y = 0; y < 3; ++y) png_read_row(png, row.data(), nullptr);
  EXPECT_EQ(row[9], 255);  // pixel (3, 2) red
  EXPECT_EQ(row[10], 0);
  EXPECT_EQ(row[0], 255);
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(f);
  std::filesystem::remove(path);
  EXPECT_FALSE(write_png("/nonexistent-dir/x.png", c, error));
  EXPECT_NE(error.find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace cmasim::cli
