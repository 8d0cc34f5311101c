// sweep.png (sweep/src/plot.cpp): a box plot panel per metric and swept dimension, drawn with
// render/'s chart code on Cairo.
#include <gtest/gtest.h>

#include "cmasim/render/png_io.hpp"
#include "helpers.hpp"
#include "records.hpp"

namespace cmasim::sweep {
namespace {

Json record(const std::string& planner, double m) {
  Json r;
  r["status"] = "ok";
  r["world"] = "w.yaml";
  r["values"] = Json::array({planner});
  r["derived"] = {{"m", m}};
  return r;
}

// The mean row of the box fill (205, 218, 242) in columns [x0, x1), or -1 when there is none.
double fill_row(const render::RgbaImage& img, int x0, int x1, int* count) {
  double sum = 0.0;
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = x0; x < x1; ++x) {
      const std::uint8_t* p = img.at(x, y);
      if (p[0] == 205 && p[1] == 218 && p[2] == 242) sum += y, ++n;
    }
  *count = n;
  return n > 0 ? sum / n : -1.0;
}

TEST(SweepPlot, OneBoxPerValueAtItsHeight) {
  const auto dir = testing::scratch("plot");
  TableInfo info;
  info.parameters = {"planner.type"};
  info.metrics = {"m"};
  std::vector<Json> records;
  for (double v : {1.0, 1.2, 1.4, 1.6}) records.push_back(record("low", v));
  for (double v : {3.0, 3.2, 3.4, 3.6}) records.push_back(record("high", v));
  write_box_plots((dir / "sweep.png").string(), info, records);
  const render::RgbaImage img = render::read_png((dir / "sweep.png").string());
  ASSERT_EQ(img.width, 420);  // one dimension (the world is the same everywhere), one metric
  ASSERT_EQ(img.height, 300);
  // Two boxes, "low" left and "high" right; image y grows downwards, so high sits higher.
  int n_low = 0, n_high = 0;
  const double y_low = fill_row(img, 0, 210, &n_low), y_high = fill_row(img, 210, 420, &n_high);
  EXPECT_GT(n_low, 200);
  EXPECT_GT(n_high, 200);
  EXPECT_LT(y_high, y_low - 60);
  // The medians in red, and dark category labels under each box.
  int red = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = img.at(x, y);
      red += p[0] > 150 && p[1] < 80 && p[2] < 80;
    }
  EXPECT_GT(red, 2 * 60);
  const auto dark_below = [&](int x0, int x1) {
    int n = 0;
    for (int y = 240; y < 280; ++y)
      for (int x = x0; x < x1; ++x) n += img.at(x, y)[0] < 120;
    return n;
  };
  EXPECT_GT(dark_below(100, 200), 15);
  EXPECT_GT(dark_below(250, 350), 15);
}

// sweep.png says how many runs each box summarises and labels its y axis (issue 25): with the
// "n = " labels and a y label, there is ink above each box and at the left edge that the same
// panel without them would not have. Compared against an empty category's panel: its column
// above the (absent) box holds no label.
TEST(SweepPlot, EachBoxSaysItsNAndTheYAxisHasALabel) {
  const auto dir = testing::scratch("plot_n");
  TableInfo info;
  info.parameters = {"planner.type"};
  info.metrics = {"time_to_goal"};
  std::vector<Json> records;
  for (double v : {1.0, 1.2, 1.4, 1.6}) {
    Json r = record("a", v);
    r["derived"] = {{"time_to_goal", v}};
    records.push_back(r);
  }
  Json none = record("b", 0.0);
  none["derived"] = {{"time_to_goal", nullptr}};
  records.push_back(none);
  write_box_plots((dir / "sweep.png").string(), info, records);
  const render::RgbaImage img = render::read_png((dir / "sweep.png").string());
  int n_low = 0;
  const double y_box = fill_row(img, 0, 210, &n_low);
  ASSERT_GT(n_low, 100);
  // Text pixels (dark) in the band 8..40 px above the box's middle, over box a and over b.
  const auto ink = [&](int x0, int x1, int y0, int y1) {
    int n = 0;
    for (int y = std::max(0, y0); y < y1; ++y)
      for (int x = x0; x < x1; ++x) n += img.at(x, y)[0] < 120 && img.at(x, y)[2] < 120;
    return n;  // grey to black: text, not the blue whiskers
  };
  int top = 0;  // the box's top row (first fill row)
  for (int y = 0; y < img.height && !top; ++y)
    for (int x = 0; x < 210 && !top; ++x) {
      const std::uint8_t* p = img.at(x, y);
      if (p[0] == 205 && p[1] == 218 && p[2] == 242) top = y;
    }
  ASSERT_GT(top, 0);
  EXPECT_LT(top, y_box);
  EXPECT_GT(ink(90, 200, top - 40, top - 4), 15);  // "n = 4" over box a
  EXPECT_EQ(ink(270, 380, top - 40, top - 4), 0);  // nothing over the empty b
  // The y label "time_to_goal [s]" above the plot at the top-left.
  EXPECT_GT(ink(0, 120, 20, 45), 30);
}

}  // namespace
}  // namespace cmasim::sweep
