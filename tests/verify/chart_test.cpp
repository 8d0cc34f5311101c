// The renderer's 2D chart (render/chart.hpp) that verify.png, example.png and figure4.png use:
// ticks, the data-to-pixel mapping, clipping, dashes, legends and the font's new glyphs.
#include "cmasim/render/chart.hpp"

#include <gtest/gtest.h>

#include "cmasim/render/bitmap_font.hpp"

namespace cmasim::render {
namespace {

constexpr Rgba kRed{255, 0, 0, 255}, kBlue{0, 0, 255, 255};

RgbaImage white(int w, int h) {
  RgbaImage img;
  img.resize(w, h);
  std::fill(img.rgba.begin(), img.rgba.end(), std::uint8_t{255});
  return img;
}

bool is(const RgbaImage& img, int x, int y, const Rgba& c) {
  const std::uint8_t* p = img.at(x, y);
  return p[0] == c[0] && p[1] == c[1] && p[2] == c[2] && p[3] == c[3];
}

int count(const RgbaImage& img, const Rgba& c) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) n += is(img, x, y, c);
  return n;
}

bool inside(const PixelBox& b, int x, int y) {
  return x > b.x && y > b.y && x < b.x + b.width - 1 && y < b.y + b.height - 1;
}

ChartSpec spec_0_10_by_0_5() {
  ChartSpec s;
  s.x_label = "x [cm]";
  s.y_label = "y [cm]";
  s.x_hi = 10.0;
  s.y_hi = 5.0;
  return s;
}

TEST(ChartTicks, StepsAreOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(tick_step(10.0, 8), 2.0);    // 1.25 per interval -> 2
  EXPECT_DOUBLE_EQ(tick_step(100.0, 8), 20.0);  // 12.5 -> 20
  EXPECT_DOUBLE_EQ(tick_step(1.0, 5), 0.2);     // exactly 0.2
  EXPECT_DOUBLE_EQ(tick_step(0.07, 7), 0.01);   // exactly 0.01
  EXPECT_DOUBLE_EQ(tick_step(240.0, 8), 50.0);  // 30 -> 50
  EXPECT_DOUBLE_EQ(tick_step(0.0, 8), 1.0);     // degenerate span
  EXPECT_EQ(tick_label(-1e-4, 0.5), "0.0");     // never "-0"
  EXPECT_EQ(tick_label(220.0, 1.0), "220");
  EXPECT_EQ(tick_label(0.25, 0.05), "0.25");
  EXPECT_EQ(tick_label(-1.5, 0.5), "-1.5");
  double lo = 219.9, hi = 222.4;  // span 2.5 over 6 intervals: step 0.5
  round_out_to_ticks(lo, hi, 6);
  EXPECT_DOUBLE_EQ(lo, 219.5);
  EXPECT_DOUBLE_EQ(hi, 222.5);
  lo = hi = 3.0;  // empty: widened by 0.5 each way, then to whole steps (0.2)
  round_out_to_ticks(lo, hi, 6);
  EXPECT_DOUBLE_EQ(lo, 2.4);
  EXPECT_DOUBLE_EQ(hi, 3.6);
}

TEST(Chart, MapsTheDataRangeOntoTheFrame) {
  RgbaImage img = white(320, 200);
  const ChartSpec s = spec_0_10_by_0_5();
  const Chart c(img, {0, 0, 320, 200}, s);
  const PixelBox b = c.plot_box();
  const ChartMargins m = chart_margins(s);
  EXPECT_EQ(b.x, m.left);
  EXPECT_EQ(b.y, m.top);
  EXPECT_NEAR(b.width, 320 - m.left - m.right, 1);
  EXPECT_NEAR(b.height, 200 - m.top - m.bottom, 1);
  // Corners of the data range are the frame's corner pixels; y grows upwards.
  EXPECT_DOUBLE_EQ(c.to_px({0, 0}).x(), b.x);
  EXPECT_DOUBLE_EQ(c.to_px({0, 0}).y(), b.y + b.height - 1);
  EXPECT_NEAR(c.to_px({10, 5}).x(), b.x + b.width - 1, 0.5);
  EXPECT_NEAR(c.to_px({10, 5}).y(), b.y, 0.5);
  // The frame is unbroken ink; the tick labels "0" sit below the origin and left of it.
  for (int x = b.x; x < b.x + b.width; ++x) {
    EXPECT_TRUE(is(img, x, b.y, s.ink)) << x;
    EXPECT_TRUE(is(img, x, b.y + b.height - 1, s.ink)) << x;
  }
  int below = 0, left = 0;
  for (int y = b.y + b.height + 4; y < b.y + b.height + 20; ++y)
    for (int x = b.x - 4; x <= b.x + 4; ++x) below += is(img, x, y, s.ink);
  for (int y = b.y + b.height - 6; y < b.y + b.height + 4; ++y)
    for (int x = 0; x < b.x - 4; ++x) left += is(img, x, y, s.ink);
  EXPECT_GT(below, 5);
  EXPECT_GT(left, 5);
}

TEST(Chart, EqualAspectUsesOneScaleForBothAxes) {
  RgbaImage img = white(600, 600);
  ChartSpec s = spec_0_10_by_0_5();
  s.equal_aspect = true;
  const Chart c(img, {0, 0, 600, 600}, s);
  EXPECT_DOUBLE_EQ(c.pixels_per_x(), c.pixels_per_y());
  // 10 x 5 units: the frame is twice as wide as high (the width limits the scale).
  EXPECT_NEAR((c.plot_box().width - 1) / 10.0, (c.plot_box().height - 1) / 5.0, 0.11);
  EXPECT_LT(c.plot_box().height, 600 / 2);
}

TEST(Chart, LinesAndPolygonsStayInsideTheFrame) {
  RgbaImage img = white(320, 200);
  Chart c(img, {0, 0, 320, 200}, spec_0_10_by_0_5());
  const PixelBox b = c.plot_box();
  c.polyline({{-5, 2.5}, {15, 2.5}, {5, 20}}, {kRed, 3});  // runs far outside on every side
  c.polygon({{-100, -100}, {100, -100}, {100, 100}, {-100, 100}}, kBlue);
  c.polyline({{-5, 1.0}, {15, 1.0}}, {kRed, 3});
  int red_outside = 0, blue_outside = 0, blue_inside = 0, interior = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const bool in = inside(b, x, y);
      interior += in;
      red_outside += !in && is(img, x, y, kRed);
      blue_outside += !in && is(img, x, y, kBlue);
      blue_inside += in && is(img, x, y, kBlue);
    }
  }
  EXPECT_EQ(red_outside, 0);
  EXPECT_EQ(blue_outside, 0);
  // The polygon covers the whole interior except the 3-pixel line drawn over it (y = 1).
  const int line_pixels = count(img, kRed);
  EXPECT_EQ(blue_inside + line_pixels, interior);
  EXPECT_EQ(line_pixels, 3 * (b.width - 2));
}

TEST(Chart, DashesContinueAcrossShortSegments) {
  RgbaImage img = white(400, 120);
  ChartSpec s = spec_0_10_by_0_5();
  Chart c(img, {0, 0, 400, 120}, s);
  // 200 segments much shorter than a dash: the dash phase must carry over from one to the next.
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i <= 200; ++i) pts.emplace_back(0.05 * i, 2.5);
  c.polyline(pts, {kRed, 1, 8.0});
  const int row = static_cast<int>(std::floor(c.to_px({0, 2.5}).y()));
  std::vector<int> runs;  // lengths of the drawn runs along the row
  int on = 0, total = 0;
  for (int x = 0; x < img.width; ++x) {
    if (is(img, x, row, kRed)) {
      ++on;
      ++total;
    } else if (on > 0) {
      runs.push_back(on);
      on = 0;
    }
  }
  if (on > 0) runs.push_back(on);
  const double span_px = c.plot_box().width - 2;
  ASSERT_GE(runs.size(), 5u);
  // A dash of 8 px covers the pixels from its start to its end, inclusive: 9 of every 16.
  for (std::size_t i = 1; i + 1 < runs.size(); ++i) EXPECT_NEAR(runs[i], 9, 1) << i;
  EXPECT_NEAR(total, 9.0 / 16.0 * span_px, 0.03 * span_px);
}

TEST(Chart, MarkersOutsideThePlotAreSkipped) {
  RgbaImage img = white(320, 200);
  Chart c(img, {0, 0, 320, 200}, spec_0_10_by_0_5());
  c.marker({20, 2}, {kRed, 0, 0.0, Marker::Disc, 4});
  EXPECT_EQ(count(img, kRed), 0);
  c.marker({5, 2.5}, {kRed, 0, 0.0, Marker::Square, 2});  // a 5 x 5 square
  EXPECT_EQ(count(img, kRed), 25);
  const Eigen::Vector2d p = c.to_px({5, 2.5});
  EXPECT_TRUE(is(img, static_cast<int>(p.x()), static_cast<int>(p.y()), kRed));
}

TEST(Legend, RowsHaveTheSampleAndTheText) {
  const std::vector<LegendEntry> e = {{"a", {kRed, 2}}, {"bbb", {kBlue, 2, 0.0, Marker::Disc}}};
  const PixelBox size = legend_size(e, 1);
  EXPECT_EQ(size.width, 4 + 22 + 6 + text_width("bbb", 1) + 6);
  EXPECT_EQ(size.height, 4 + 2 * 12 + 2);
  RgbaImage img = white(100, 60);
  draw_legend(img, 10, 10, e, 1);
  EXPECT_TRUE(is(img, 10 + 6, 10 + 4 + 5, kRed));         // row 0 sample, left end
  EXPECT_TRUE(is(img, 10 + 15, 10 + 4 + 12 + 5, kBlue));  // row 1 sample (marker centre)
}

TEST(BitmapFont, DrawsPrintableAsciiAndKeepsTheOldGlyphs) {
  RgbaImage img = white(40, 10);
  draw_text(img, 0, 0, "A1x", kRed, 1);
  // 'A' row 0 is 0x0E (columns 1..3), row 4 is 0x1F (all five).
  EXPECT_FALSE(is(img, 0, 0, kRed));
  for (int col = 1; col <= 3; ++col) EXPECT_TRUE(is(img, col, 0, kRed));
  for (int col = 0; col < 5; ++col) EXPECT_TRUE(is(img, col, 4, kRed));
  // '1' (0x04, 0x0C, 0x04, ..., 0x0E) at x = 6: column 2 set in every row.
  for (int row = 0; row < 7; ++row) EXPECT_TRUE(is(img, 6 + 2, row, kRed)) << row;
  // 'x' (0, 0, 0x11, ...) at x = 12: nothing in rows 0-1, both outer columns in row 2.
  EXPECT_FALSE(is(img, 12, 1, kRed));
  EXPECT_TRUE(is(img, 12, 2, kRed));
  EXPECT_TRUE(is(img, 16, 2, kRed));
  // A character outside ' '..'~' draws as a box (0x1F top row).
  RgbaImage box = white(6, 8);
  draw_text(box, 0, 0, "\x01", kRed, 1);
  for (int col = 0; col < 5; ++col) EXPECT_TRUE(is(box, col, 0, kRed));
  EXPECT_FALSE(is(box, 2, 3, kRed));
}

}  // namespace
}  // namespace cmasim::render
