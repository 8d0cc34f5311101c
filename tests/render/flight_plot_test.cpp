// flight.png (render/flight_plot.cpp): three charts sharing the time axis, one line a drone in
// its community's colour, drawn with the Cairo chart code.
#include "cmasim/render/flight_plot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "cmasim/render/chart.hpp"
#include "cmasim/render/renderer.hpp"
#include "test_scenes.hpp"

namespace cmasim::render {
namespace {

// The colour `c` at least 40 % over white (an anti-aliased thin line's pixels are blends):
// p = white + a (c - white) with a >= 0.4, within 12 levels on every channel.
bool tinted(const RgbaImage& img, int x, int y, const Eigen::Vector3f& c) {
  const std::uint8_t* p = img.at(x, y);
  const Eigen::Vector3d px(p[0], p[1], p[2]),
      d = 255.0 * c.cast<double>() - Eigen::Vector3d(255, 255, 255);
  const double a = (px - Eigen::Vector3d(255, 255, 255)).dot(d) / d.squaredNorm();
  return a >= 0.4 && (Eigen::Vector3d(255, 255, 255) + a * d - px).cwiseAbs().maxCoeff() <= 12.0;
}

TEST(FlightPlot, ThreeAlignedChartsWithEveryDronesLine) {
  const WorldSpec w = test::small_world();
  ASSERT_FALSE(w.drones.empty());
  FlightTrace trace;
  trace.drones.resize(w.drones.size());
  for (int i = 0; i <= 200; ++i) {
    const float t = 0.05f * static_cast<float>(i);
    const float clearance = i < 100 ? 3.0f - 0.02f * static_cast<float>(i) : INFINITY;
    trace.drones[0].push_back({t, std::min(1.0f, t), i == 0 ? 0.0f : 0.5f, clearance});
  }
  const RgbaImage img = draw_flight_plot(w, trace);
  ASSERT_EQ(img.width, 1000);
  ASSERT_EQ(img.height, 900);
  const Eigen::Vector3f c = community_color(w.drones[0].community);
  // Each third holds a chart with the drone's line; the frames' left edges line up.
  int left_edge[3];
  for (int k = 0; k < 3; ++k) {
    int line = 0;
    for (int y = 300 * k; y < 300 * (k + 1); ++y)
      for (int x = 0; x < img.width; ++x) line += tinted(img, x, y, c);
    EXPECT_GT(line, 400) << k;  // 10 s across ~900 px
    left_edge[k] = -1;
    for (int x = 0; x < img.width / 4 && left_edge[k] < 0; ++x) {
      int dark = 0;
      for (int y = 300 * k + 120; y < 300 * k + 220; ++y) dark += img.at(x, y)[0] < 60;
      if (dark == 100) left_edge[k] = x;
    }
    EXPECT_GT(left_edge[k], 20) << k;  // room for the tick labels
  }
  EXPECT_EQ(left_edge[0], left_edge[1]);
  EXPECT_EQ(left_edge[1], left_edge[2]);
  // The line is exactly where it should be: in the top chart, at t = 10 s the speed is 1 m/s,
  // near the top (the axis ends at 1.1 x the largest of vmax and the speeds).
  int top_rows = 0;  // the axis spans ~230 px from y ~ 50 down: 1 m/s is above y = 120
  for (int y = 0; y < 300; ++y) top_rows += tinted(img, img.width - 30, y, c) && y < 120;
  EXPECT_GT(top_rows, 0);
}

// kDenseLines drones: the lines are stroked with Cairo's fast anti-aliasing, and each is still
// where it belongs. 199 drones fly at 0.5 m/s and one at 1 m/s: near the end of the top chart,
// both speeds are drawn, about 100 px apart, with white between them.
TEST(FlightPlot, ADenseChartStillDrawsEveryLineWhereItBelongs) {
  WorldSpec w = test::small_world();
  ASSERT_FALSE(w.drones.empty());
  const DroneSpec first = w.drones[0];
  w.drones.assign(static_cast<std::size_t>(kDenseLines), first);
  FlightTrace trace;
  trace.drones.resize(w.drones.size());
  for (std::size_t d = 0; d < trace.drones.size(); ++d)
    for (int i = 0; i <= 200; ++i)
      trace.drones[d].push_back(
          {0.05f * static_cast<float>(i), d == 0 ? 1.0f : 0.5f, 0.5f, INFINITY});
  const RgbaImage img = draw_flight_plot(w, trace);
  const Eigen::Vector3f c = community_color(first.community);
  std::vector<int> rows;
  for (int y = 0; y < 300; ++y)
    if (tinted(img, img.width - 60, y, c)) rows.push_back(y);
  ASSERT_GE(rows.size(), 2u);
  EXPECT_GT(rows.back() - rows.front(), 60);  // 0.5 m/s on an axis of ~230 px up to 1.1 m/s
  int gap = 0;
  for (std::size_t k = 1; k < rows.size(); ++k) gap = std::max(gap, rows[k] - rows[k - 1]);
  EXPECT_GT(gap, 60);  // two lines, not one smeared band
}

}  // namespace
}  // namespace cmasim::render
