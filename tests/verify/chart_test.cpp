// The renderer's 2D chart (render/chart.hpp, drawn with Cairo) that flight.png, verify.png,
// example.png, figure4.png and sweep.png use: ticks, the data-to-pixel mapping, clipping, lines
// along their projection, dashes, markers, legends, and the canvas's text.
#include "cmasim/render/chart.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cmasim::render {
namespace {

constexpr Rgba kRed{255, 0, 0, 255}, kBlue{0, 0, 255, 255};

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

// Any trace of red (pure or blended over white, grey or blue): red well above green.
bool reddish(const RgbaImage& img, int x, int y) {
  const std::uint8_t* p = img.at(x, y);
  return p[0] > p[1] + 40;
}
// Text and frame ink (dark grey), or anti-aliased edges of it.
bool dark(const RgbaImage& img, int x, int y) {
  const std::uint8_t* p = img.at(x, y);
  return p[0] < 140 && p[1] < 140 && p[2] < 140;
}
int count_dark(const RgbaImage& img, int x0, int y0, int x1, int y1) {  // [x0, x1) x [y0, y1)
  int n = 0;
  for (int y = std::max(0, y0); y < std::min(img.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(img.width, x1); ++x) n += dark(img, x, y);
  return n;
}
bool white_px(const RgbaImage& img, int x, int y) {
  return is(img, x, y, kWhite);
}

// Distance from the point to the segment a..b.
double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * d)).norm();
}

// The interior: strictly inside the 1 px frame.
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
  Canvas cv(320, 200);
  const ChartSpec s = spec_0_10_by_0_5();
  const Chart c(cv, {0, 0, 320, 200}, s);
  const RgbaImage img = cv.image();
  const PixelBox b = c.plot_box();
  const ChartMargins m = chart_margins(s);
  EXPECT_EQ(b.x, m.left);
  EXPECT_EQ(b.y, m.top);
  EXPECT_NEAR(b.width, 320 - m.left - m.right, 1);
  EXPECT_NEAR(b.height, 200 - m.top - m.bottom, 1);
  // Corners of the data range are the centres of the frame's corner pixels; y grows upwards.
  EXPECT_DOUBLE_EQ(c.to_px({0, 0}).x(), b.x + 0.5);
  EXPECT_DOUBLE_EQ(c.to_px({0, 0}).y(), b.y + b.height - 0.5);
  EXPECT_NEAR(c.to_px({10, 5}).x(), b.x + b.width - 0.5, 0.5);
  EXPECT_NEAR(c.to_px({10, 5}).y(), b.y + 0.5, 0.5);
  // The frame is an unbroken 1 px line of ink on whole pixels (crisp, not smeared).
  for (int x = b.x; x < b.x + b.width; ++x) {
    EXPECT_TRUE(is(img, x, b.y, s.ink)) << x;
    EXPECT_TRUE(is(img, x, b.y + b.height - 1, s.ink)) << x;
    EXPECT_FALSE(is(img, x, b.y - 1, s.ink)) << x;
  }
  for (int y = b.y; y < b.y + b.height; ++y) EXPECT_TRUE(is(img, b.x, y, s.ink)) << y;
  // Tick labels: "0" below the origin and left of it, "10" below the right end, "5" left of
  // the top; nothing between the x labels' rows where no tick is.
  const int below = b.y + b.height + 2, label_h = 16;
  EXPECT_GT(count_dark(img, b.x - 5, below, b.x + 6, below + label_h), 8);
  EXPECT_GT(count_dark(img, b.x + b.width - 9, below, b.x + b.width + 8, below + label_h), 12);
  EXPECT_GT(count_dark(img, 0, b.y + b.height - 8, b.x - 2, b.y + b.height + 8), 8);
  EXPECT_GT(count_dark(img, 0, b.y - 7, b.x - 2, b.y + 8), 8);
  const double x1 = c.to_px({1, 0}).x();  // halfway between the ticks at 0 and 2
  EXPECT_EQ(count_dark(img, static_cast<int>(x1) - 2, below + 4, static_cast<int>(x1) + 3,
                       below + label_h),
            0);
  // The axis labels: "x [cm]" centred under the plot, "y [cm]" above the y axis.
  EXPECT_GT(count_dark(img, b.x + b.width / 2 - 15, below + label_h, b.x + b.width / 2 + 15, 200),
            20);
  EXPECT_GT(count_dark(img, 0, 0, b.x + 40, b.y - 2), 20);
}

TEST(Chart, EqualAspectUsesOneScaleForBothAxes) {
  Canvas cv(600, 600);
  ChartSpec s = spec_0_10_by_0_5();
  s.equal_aspect = true;
  const Chart c(cv, {0, 0, 600, 600}, s);
  EXPECT_DOUBLE_EQ(c.pixels_per_x(), c.pixels_per_y());
  // 10 x 5 units: the frame is twice as wide as high (the width limits the scale).
  EXPECT_NEAR((c.plot_box().width - 1) / 10.0, (c.plot_box().height - 1) / 5.0, 0.11);
  EXPECT_LT(c.plot_box().height, 600 / 2);
}

TEST(Chart, LinesAndPolygonsStayInsideTheFrame) {
  Canvas cv(320, 200);
  Chart c(cv, {0, 0, 320, 200}, spec_0_10_by_0_5());
  const PixelBox b = c.plot_box();
  c.polyline({{-5, 2.5}, {15, 2.5}, {5, 20}}, {kRed, 3});  // runs far outside on every side
  c.polygon({{-100, -100}, {100, -100}, {100, 100}, {-100, 100}}, kBlue);
  c.polyline({{-5, 1.0}, {15, 1.0}}, {kRed, 3});
  const RgbaImage img = cv.image();
  const double line_y = c.to_px({0, 1.0}).y();
  int red_outside = 0, blue_outside = 0, interior = 0, blue_inside = 0, off_line = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const bool in = inside(b, x, y);
      interior += in;
      red_outside += !in && reddish(img, x, y);
      blue_outside += !in && img.at(x, y)[2] > img.at(x, y)[0] + 40;
      blue_inside += in && is(img, x, y, kBlue);
      // Red only where the 3 px line at y = 1 covers part of the pixel (|dy| < 1.5 + 0.5).
      off_line += in && reddish(img, x, y) && std::abs(y + 0.5 - line_y) >= 2.0;
    }
  }
  EXPECT_EQ(red_outside, 0);
  EXPECT_EQ(blue_outside, 0);
  EXPECT_EQ(off_line, 0);
  // Every column of the interior has the line's full colour in at least 2 rows (3 px wide) and
  // the polygon's elsewhere: the polygon covers the interior, the rows off the line exactly.
  for (int x = b.x + 1; x < b.x + b.width - 1; ++x) {
    int red = 0;
    for (int y = b.y + 1; y < b.y + b.height - 1; ++y) red += is(img, x, y, kRed);
    EXPECT_GE(red, 2) << x;
    EXPECT_LE(red, 3) << x;
  }
  EXPECT_GE(blue_inside, interior - 5 * (b.width - 2));
}

TEST(Chart, APolylinesPixelsLieAlongItsProjection) {
  Canvas cv(400, 300);
  Chart c(cv, {0, 0, 400, 300}, spec_0_10_by_0_5());
  const std::vector<Eigen::Vector2d> pts = {{1, 1}, {4, 4}, {9, 0.5}};
  c.polyline(pts, {kRed, 2});
  const RgbaImage img = cv.image();
  const Eigen::Vector2d a = c.to_px(pts[0]), m = c.to_px(pts[1]), e = c.to_px(pts[2]);
  int red = 0, strays = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      if (!reddish(img, x, y)) continue;
      ++red;
      const Eigen::Vector2d p(x + 0.5, y + 0.5);
      // Half the width, plus half a pixel diagonal for partly covered pixels.
      strays += std::min(distance_to_segment(p, a, m), distance_to_segment(p, m, e)) > 1.0 + 0.75;
    }
  }
  EXPECT_EQ(strays, 0);
  // And the line is there all along: the pixel under every point of it is red.
  for (double t = 0.0; t <= 1.0; t += 0.01) {
    for (const auto& [p, q] : {std::pair{a, m}, std::pair{m, e}}) {
      const Eigen::Vector2d s = p + t * (q - p);
      EXPECT_TRUE(reddish(img, static_cast<int>(s.x()), static_cast<int>(s.y()))) << s.transpose();
    }
  }
  EXPECT_GT(red, 2 * static_cast<int>((m - a).norm() + (e - m).norm()) * 9 / 10);
}

TEST(Chart, NonFiniteAndFarPointsBreakOrClipTheLine) {
  Canvas cv(400, 200);
  Chart c(cv, {0, 0, 400, 200}, spec_0_10_by_0_5());
  // A gap at the NaN; a segment to 1e15 (far beyond Cairo's fixed-point range) keeps its
  // visible part.
  c.polyline({{1, 1.5}, {3, 1.5}, {NAN, 1.5}, {6, 1.5}, {8, 1.5}}, {kRed, 2});
  c.polyline({{1, 4}, {1e15, 4}}, {kBlue, 2});
  const RgbaImage img = cv.image();
  const auto at = [&](double x, double y) {
    const Eigen::Vector2d p = c.to_px({x, y});
    return img.at(static_cast<int>(p.x()), static_cast<int>(p.y()));
  };
  EXPECT_GT(at(2, 1.5)[0], at(2, 1.5)[1] + 100);
  EXPECT_GT(at(7, 1.5)[0], at(7, 1.5)[1] + 100);
  EXPECT_EQ(at(4.5, 1.5)[1], 255);  // nothing between 3 and 6
  for (double x = 1.5; x < 10; x += 0.5) EXPECT_GT(at(x, 4)[2], at(x, 4)[0] + 100) << x;
}

TEST(Chart, DashesHaveGapsAndContinueAcrossShortSegments) {
  Canvas cv(400, 120);
  Chart c(cv, {0, 0, 400, 120}, spec_0_10_by_0_5());
  // 200 segments much shorter than a dash: the dash phase must carry over from one to the next.
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i <= 200; ++i) pts.emplace_back(0.05 * i, 2.5);
  c.polyline(pts, {kRed, 2, 8.0});
  const RgbaImage img = cv.image();
  // A 2 px line covers the row it is centred in completely.
  const int row = static_cast<int>(std::floor(c.to_px({0, 2.5}).y()));
  std::vector<int> runs, gaps;  // lengths of the drawn (full red) runs and the white gaps
  int on = 0, off = 0, total = 0;
  const PixelBox b = c.plot_box();
  for (int x = b.x + 1; x < b.x + b.width - 1; ++x) {
    const bool red = img.at(x, row)[0] > 200 && img.at(x, row)[1] < 128;
    const bool gap = !reddish(img, x, row);  // white, or a grid line crossing
    total += red;
    if (red) {
      ++on;
    } else if (on > 0) {
      runs.push_back(on);
      on = 0;
    }
    if (gap) {
      ++off;
    } else if (off > 0) {
      gaps.push_back(off);
      off = 0;
    }
  }
  const double span_px = b.width - 2;
  ASSERT_GE(runs.size(), 5u);
  ASSERT_GE(gaps.size(), 5u);
  // 8 px dashes and 8 px gaps; an edge pixel shared with a gap is a blend (a dash in neither
  // count, in the gap's when it is faint).
  for (std::size_t i = 1; i + 1 < runs.size(); ++i) EXPECT_NEAR(runs[i], 8, 1) << i;
  for (std::size_t i = 1; i + 1 < gaps.size(); ++i) EXPECT_NEAR(gaps[i], 8, 1) << i;
  EXPECT_NEAR(total, 0.5 * span_px, 0.08 * span_px);
}

TEST(Chart, MarkersOutsideThePlotAreSkipped) {
  Canvas cv(320, 200);
  Chart c(cv, {0, 0, 320, 200}, spec_0_10_by_0_5());
  c.marker({20, 2}, {kRed, 0, 0.0, Marker::Disc, 4});
  int red = 0;
  RgbaImage img = cv.image();
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) red += reddish(img, x, y);
  EXPECT_EQ(red, 0);
  // A square of radius 2 centred on a pixel centre: exactly 5 x 5 whole pixels, no blends.
  const PixelBox b = c.plot_box();
  const Eigen::Vector2d p(40.0 / c.pixels_per_x(), 30.0 / c.pixels_per_y());
  const Eigen::Vector2d px = c.to_px(p);
  EXPECT_DOUBLE_EQ(px.x(), b.x + 40.5);
  c.marker(p, {kRed, 0, 0.0, Marker::Square, 2});
  img = cv.image();
  red = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) red += reddish(img, x, y);
  EXPECT_EQ(count(img, kRed), 25);
  EXPECT_EQ(red, 25);
  EXPECT_TRUE(is(img, b.x + 40, static_cast<int>(px.y()), kRed));
  EXPECT_TRUE(is(img, b.x + 38, static_cast<int>(px.y()) - 2, kRed));
  EXPECT_FALSE(is(img, b.x + 37, static_cast<int>(px.y()), kRed));
}

TEST(Canvas, TakeImageHandsOverThePictureAndEndsTheCanvas) {
  Canvas cv(64, 32);
  cv.fill_rect(8, 8, 4, 4, kRed);
  const RgbaImage& seen = cv.image();
  ASSERT_TRUE(is(seen, 9, 9, kRed));
  const std::uint8_t* bytes = seen.rgba.data();
  const RgbaImage img = cv.take_image();
  EXPECT_EQ(img.rgba.data(), bytes);  // handed over, not copied
  EXPECT_EQ(img.width, 64);
  EXPECT_TRUE(is(img, 9, 9, kRed));
  EXPECT_TRUE(is(img, 20, 20, kWhite));
  EXPECT_THROW(cv.fill_rect(0, 0, 1, 1, kRed), std::logic_error);
  EXPECT_THROW(cv.text(1, 1, "x", {}), std::logic_error);
}

TEST(Chart, CategoryAxisNamesItsTicksAndShortensLongNames) {
  Canvas cv(300, 200);
  ChartSpec s = spec_0_10_by_0_5();
  s.x_lo = 0.5;
  s.x_hi = 3.5;
  s.x_categories = {"cma", "a very long category name indeed", "x"};
  const Chart c(cv, {0, 0, 300, 200}, s);
  const RgbaImage img = cv.image();
  const PixelBox b = c.plot_box();
  const int below = b.y + b.height + 2;
  const double slot = c.pixels_per_x();
  for (int k = 1; k <= 3; ++k) {
    const int x = static_cast<int>(c.to_px({static_cast<double>(k), 0}).x());
    EXPECT_GT(count_dark(img, x - 6, below, x + 7, below + 16), 6) << k;
  }
  // The long name stays inside its own slot: nothing dark in the gaps between the slots'
  // label rows beyond half a slot from each tick.
  const int x2 = static_cast<int>(c.to_px({2, 0}).x());
  EXPECT_EQ(count_dark(img, x2 - static_cast<int>(slot / 2), below,
                       x2 - static_cast<int>(slot / 2) + 2, below + 14),
            0);
  EXPECT_EQ(count_dark(img, x2 + static_cast<int>(slot / 2) - 1, below,
                       x2 + static_cast<int>(slot / 2) + 1, below + 14),
            0);
  const std::string fitted = fit_text(s.x_categories[1], slot - 0.4 * s.text_px, s.text_px);
  EXPECT_LT(fitted.size(), s.x_categories[1].size());
  EXPECT_EQ(fitted.substr(fitted.size() - 3), "\u2026");
}

TEST(Legend, RowsHaveTheSampleAndTheTextInsideTheBox) {
  const std::vector<LegendEntry> e = {{"a", {kRed, 2}},
                                      {"bbbbbbbb", {kBlue, 2, 0.0, Marker::Disc}, "12.50 cm"}};
  const PixelBox size = legend_size(e, 12.0);
  const PixelBox wider = legend_size({{"a", {kRed, 2}}, {"bbbbbbbbbbbbbbbb", {kBlue, 2}}}, 12.0);
  EXPECT_GT(wider.width, size.width - text_width("12.50 cm", 12.0) + 20);
  EXPECT_GT(legend_size(e, 24.0).height, 1.8 * size.height);  // scales with the text
  Canvas cv(300, 100);
  draw_legend(cv, 10, 10, e, 12.0);
  const RgbaImage img = cv.image();
  // Nothing outside the box; its border is grey all round.
  int outside = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const bool in = x >= 10 && y >= 10 && x < 10 + size.width && y < 10 + size.height;
      outside += !in && !white_px(img, x, y);
    }
  EXPECT_EQ(outside, 0);
  for (int x = 10; x < 10 + size.width; ++x) {
    EXPECT_TRUE(is(img, x, 10, {150, 150, 150, 255})) << x;
    EXPECT_TRUE(is(img, x, 10 + size.height - 1, {150, 150, 150, 255})) << x;
  }
  // Row 0's sample is red at the left, row 1's marker blue in the sample's middle.
  const int row0 = 10 + size.height / 4, row1 = 10 + 3 * size.height / 4;
  EXPECT_TRUE(reddish(img, 10 + 9, row0));
  const std::uint8_t* m = img.at(10 + 6 + 13, row1);
  EXPECT_GT(m[2], m[0] + 100);
  // Each row's text is drawn right of its sample; the value column ends at the right edge.
  const int text_x = 10 + 6 + 27 + 6;
  EXPECT_GT(count_dark(img, text_x, 11, text_x + 10, 10 + size.height / 2), 5);
  EXPECT_GT(count_dark(img, text_x, 10 + size.height / 2, text_x + 60, 10 + size.height - 1), 30);
  const int right = 10 + size.width - 1;
  EXPECT_GT(count_dark(img, right - 12, 10 + size.height / 2, right - 2, 10 + size.height - 1), 5);
  EXPECT_EQ(count_dark(img, right - 5, 11, right - 1, 10 + size.height / 2), 0);  // row 0 has none
}

TEST(Legend, ARowDrawsItsEntriesSideBySideWithinItsWidth) {
  const std::vector<LegendEntry> e = {{"alpha", {kRed, 2}}, {"beta", {kBlue, 2}}};
  const double w = legend_row_width(e, 12.0);
  EXPECT_NEAR(w, legend_row_width({e[0]}, 12.0) + 1.2 * 12.0 + legend_row_width({e[1]}, 12.0),
              1e-9);
  Canvas cv(300, 40);
  draw_legend_row(cv, 20, 20, e, 12.0);
  const RgbaImage img = cv.image();
  int x_lo = 1000, x_hi = -1, red_hi = -1, blue_lo = 1000;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      if (white_px(img, x, y)) continue;
      x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x);
      if (reddish(img, x, y)) red_hi = std::max(red_hi, x);
      if (img.at(x, y)[2] > img.at(x, y)[0] + 40) blue_lo = std::min(blue_lo, x);
    }
  EXPECT_GE(x_lo, 19);
  EXPECT_LE(x_hi, 20 + w + 1);
  EXPECT_GT(x_hi, 20 + w - 6);      // the last text ends near the row's end
  EXPECT_LT(red_hi, blue_lo - 30);  // alpha's sample, its text, then beta's sample
  EXPECT_GT(count_dark(img, red_hi + 3, 10, blue_lo - 3, 30), 20);
}

TEST(CanvasText, IsAlignedAsAskedAndMeasuredAsDrawn) {
  Canvas cv(300, 60);
  const TextStyle centred{20.0, kInk, false, HAlign::Center, VAlign::Middle};
  cv.text(150, 30, "0123456789", centred);
  const RgbaImage img = cv.image();
  int x_lo = 1000, x_hi = -1, y_lo = 1000, y_hi = -1;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (dark(img, x, y)) {
        x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x);
        y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
      }
  const double w = text_width("0123456789", 20.0);
  // DejaVu Sans digits: 0.636 em each, advances rounded to whole pixels (hinted metrics).
  EXPECT_NEAR(w, 10 * 0.636 * 20.0, 5.0);
  EXPECT_NEAR(x_hi + 1 - x_lo, w, 4.0);  // less the side bearings
  EXPECT_NEAR(0.5 * (x_lo + x_hi + 1), 150.0, 1.5);
  EXPECT_NEAR(0.5 * (y_lo + y_hi + 1), 30.0, 1.5);  // digits centred on y
  EXPECT_NEAR(y_hi + 1 - y_lo, 0.729 * 20.0, 2.0);  // their height: DejaVu's cap height
  EXPECT_GT(line_height(20.0), 20.0);
  EXPECT_LT(line_height(20.0), 25.0);
}

TEST(CanvasText, InvalidUtf8IsShownAndDrawingGoesOn) {
  Canvas cv(100, 40);
  cv.text(5, 5, "a\xff\xc0z", {14.0});  // Cairo would stop drawing for good on these bytes
  cv.fill_rect(60, 10, 10, 10, kRed);
  const RgbaImage img = cv.image();
  EXPECT_TRUE(is(img, 65, 15, kRed));
  EXPECT_GT(count_dark(img, 0, 0, 55, 40), 20);
  EXPECT_NEAR(text_width("a\xff\xc0z", 14.0), text_width("a\uFFFD\uFFFDz", 14.0), 1e-9);
  EXPECT_EQ(fit_text("short", 100.0, 12.0), "short");
  EXPECT_LE(text_width(fit_text("a rather long label", 40.0, 12.0), 12.0), 40.0);
  EXPECT_EQ(fit_text("abc", 0.5, 12.0), "");
}

}  // namespace
}  // namespace cmasim::render
