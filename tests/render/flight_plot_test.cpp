// flight.png (render/flight_plot.cpp): three charts sharing the time axis, one line a drone in
// its community's colour, drawn with the Cairo chart code.
#include "cmasim/render/flight_plot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "cmasim/render/chart.hpp"
#include "cmasim/render/png_io.hpp"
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

// Pictures that tell the truth (issue 25): the clearance axis goes below 0 when a drone
// overlaps an obstacle, each contact is a red tick across the drone's line at its time, the
// axis reaches the largest clearance (no fixed 0-5 m), and each community has its own vmax
// line in its colour.
TEST(FlightPlot, ShowsOverlapContactsAndEveryCommunitysVmax) {
  WorldSpec w = test::small_world();
  ASSERT_EQ(w.communities.size(), 2u);
  w.communities[0].planner.vmax = 1.0;
  w.communities[1].planner.vmax = 2.0;
  FlightTrace trace;
  trace.drones.resize(w.drones.size());
  trace.contacts.resize(w.drones.size());
  // Drone 0 (alpha): clearance 8 m down to -0.3 m (overlap) at t = 5 s and back up.
  for (int i = 0; i <= 200; ++i) {
    const float t = 0.05f * static_cast<float>(i);
    const float c = -0.3f + 8.3f * std::abs(t - 5.0f) / 5.0f;
    trace.drones[0].push_back({t, 0.5f, 0.5f, c});
  }
  trace.contacts[0].push_back({5.0f, ContactKind::DroneObstacle});
  trace.contact_count[static_cast<std::size_t>(ContactKind::DroneObstacle)] = 1;
  const RgbaImage img = draw_flight_plot(w, trace);
  const auto is = [&](int x, int y, int r, int g, int b) {
    const std::uint8_t* p = img.at(x, y);
    return std::abs(p[0] - r) <= 8 && std::abs(p[1] - g) <= 8 && std::abs(p[2] - b) <= 8;
  };
  // The dashed contact line (grey 110) in the bottom chart, and the line's lowest pixel below it.
  int zero_row = -1, lowest = -1, highest = img.height;
  const Eigen::Vector3f alpha = community_color(0);
  for (int y = 620; y < 880; ++y)
    for (int x = 60; x < img.width - 20; ++x) {
      if (zero_row < 0 && is(x, y, 110, 110, 110)) zero_row = y;
      if (tinted(img, x, y, alpha)) lowest = std::max(lowest, y), highest = std::min(highest, y);
    }
  ASSERT_GT(zero_row, 0);
  EXPECT_GT(lowest, zero_row + 5);  // the overlap is drawn, not clipped at 0
  EXPECT_LT(highest, 660);          // 8 m is near the top, not cut at 5 m
  // The red tick: pure red pixels in the bottom chart, in one column band at t = 5 s.
  int red = 0, x_lo = img.width, x_hi = -1;
  for (int y = 600; y < img.height; ++y)
    for (int x = 60; x < img.width - 20; ++x)
      if (is(x, y, 230, 0, 0) && y > 640) {
        ++red;
        x_lo = std::min(x_lo, x);
        x_hi = std::max(x_hi, x);
      }
  EXPECT_GT(red, 8);
  EXPECT_LE(x_hi - x_lo, 4);
  // Both vmax lines in the speed chart: alpha's at 1 m/s and beta's (no drone data) at 2 m/s.
  const Eigen::Vector3f beta = community_color(1);
  int beta_px = 0;
  for (int y = 40; y < 290; ++y)
    for (int x = 100; x < img.width - 20; ++x) beta_px += tinted(img, x, y, beta);
  EXPECT_GT(beta_px, 200);  // a dashed line across the chart
  write_png(testing::TempDir() + "/flight_contacts.png", img);
}

}  // namespace
}  // namespace cmasim::render
