#include <gtest/gtest.h>

#include "cmasim/render/paths_plot.hpp"
#include "cmasim/render/png_io.hpp"
#include "cmasim/render/renderer.hpp"
#include "test_scenes.hpp"

namespace cmasim::render {
namespace {

TEST(PathRecorder, SamplesAtItsIntervalAndStaysBounded) {
  const WorldSpec w = test::small_world();
  SimState s = test::initial_state(w);
  PathRecorder rec(0.05, 64);
  for (auto& d : s.drones) d.p_WB.x() = 0.0;
  rec.on_start(w, s);
  // 240 Hz for 10 s; x encodes time so the samples' times can be checked.
  for (int tick = 1; tick <= 2400; ++tick) {
    s.t = tick / 240.0;
    s.tick = tick;
    for (auto& d : s.drones) d.p_WB.x() = s.t;
    rec.on_step(w, s);
  }
  rec.on_finish(w, s, true);
  // 10 s at 0.05 s is 201 samples: more than 64, so it halved twice (0.2 s).
  EXPECT_DOUBLE_EQ(rec.interval_s(), 0.2);
  const auto& p = rec.path(0);
  ASSERT_LE(p.size(), 65u);
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    EXPECT_NEAR(p[i].x(), 0.2 * i, 1.0 / 240.0) << i;  // evenly spaced after decimation
  }
  EXPECT_DOUBLE_EQ(p.back().x(), 10.0);  // the final position is always kept
}

// The arena's frame in a paths plot: the columns and the row that are dark over most of it.
struct Frame {
  int left = -1, right = -1, bottom = -1;
};
bool dark_at(const RgbaImage& img, int x, int y) {
  const std::uint8_t* p = img.at(x, y);
  return p[0] < 60 && p[1] < 60 && p[2] < 60;
}
Frame arena_frame(const RgbaImage& img) {
  Frame f;
  // The middle band of rows lies inside the arena (title above, axis labels below).
  const int band0 = img.height * 35 / 100, band1 = img.height * 65 / 100;
  for (int x = 0; x < img.width; ++x) {
    int n = 0;
    for (int y = band0; y < band1; ++y) n += dark_at(img, x, y);
    if (n > 0.95 * (band1 - band0)) {
      if (f.left < 0) f.left = x;
      f.right = x;
    }
  }
  for (int y = img.height - 1; y >= 0 && f.bottom < 0 && f.left >= 0; --y) {
    int n = 0;
    for (int x = f.left; x <= f.right; ++x) n += dark_at(img, x, y);
    if (n > 0.9 * (f.right - f.left)) f.bottom = y;
  }
  return f;
}

TEST(PathsPlot, DrawsPathsObstaclesAndAxesWhereExpected) {
  WorldSpec w = test::small_world();
  SimState s = test::initial_state(w);
  PathRecorder rec(0.1, 1000);
  rec.on_start(w, s);
  for (int k = 1; k <= 30; ++k) {
    s.t = 0.1 * k;
    s.drones[0].p_WB =
        w.drones[0].start_W + (k / 30.0) * (w.drones[0].goal_W - w.drones[0].start_W);
    rec.on_step(w, s);
  }
  const RgbaImage img = draw_paths_plot(w, rec, 500, 400);
  ASSERT_EQ(img.width, 500);
  const auto dark = [&](int x, int y) { return dark_at(img, x, y); };
  const auto [left, right, bottom] = arena_frame(img);
  ASSERT_GT(right - left, 100);
  ASSERT_GT(bottom, 0);
  const double ppm = (right - left) / w.arena.size.x();
  // 1:1 aspect: the frame's height is the arena's y size at the same scale.
  int top = -1;
  for (int y = 0; y < bottom && top < 0; ++y) {
    int n = 0;
    for (int x = left; x <= right; ++x) n += dark(x, y);
    if (n > 0.9 * (right - left)) top = y;
  }
  EXPECT_NEAR((bottom - top) / ppm, w.arena.size.y(), 2.0 / ppm);
  // The frame is unbroken (no pixel skipped by the line drawing).
  for (int row : {top, bottom}) {
    int n = 0;
    for (int x = left; x <= right; ++x) n += dark(x, row);
    EXPECT_EQ(n, right - left + 1) << "row " << row;
  }
  auto pixel = [&](double x, double y) {
    return img.at(static_cast<int>(left + x * ppm), static_cast<int>(bottom - y * ppm));
  };
  // The midpoint of drone 0's straight path has its community's colour (the path is 3 px wide
  // and anti-aliased: its core pixels are exact, within a pixel of the mapped point).
  const Vec3 mid = 0.5 * (w.drones[0].start_W + w.drones[0].goal_W);
  const Eigen::Vector3f c = community_color(0);
  bool exact = false;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const std::uint8_t* m = img.at(static_cast<int>(left + mid.x() * ppm) + dx,
                                     static_cast<int>(bottom - mid.y() * ppm) + dy);
      exact = exact || (std::abs(m[0] - c.x() * 255) <= 2 && std::abs(m[1] - c.y() * 255) <= 2 &&
                        std::abs(m[2] - c.z() * 255) <= 2);
    }
  }
  EXPECT_TRUE(exact);
  // The sphere's centre is filled grey; (1.6, 2.2), 0.63 m from it (r = 0.4) and off the
  // grid lines, is background.
  const std::uint8_t* o = pixel(1.0, 2.0);
  EXPECT_EQ(o[0], 200);
  const std::uint8_t* bg = pixel(1.6, 2.2);
  EXPECT_GT(bg[0], 240);
  // The tick label "0" is drawn centred under the origin, below the tick mark (anti-aliased
  // text: its strokes are mostly grey at this size, so "inked" is darker than mid-grey).
  int label = 0;
  for (int y = bottom + 5; y < img.height; ++y) {
    for (int x = left - 12; x < left + 12; ++x) label += img.at(x, y)[0] < 128;
  }
  EXPECT_GT(label, 10);
  write_png(testing::TempDir() + "/paths.png", img);
}

// Contacts are marked where they happened (issue 25): a drone-obstacle contact at A and a
// drone-arena one at B give a red and a black cross there, and the legend counts them.
TEST(PathsPlot, MarksEachContactWhereItStarted) {
  WorldSpec w = test::small_world();
  SimState s = test::initial_state(w);
  PathRecorder rec(0.1, 1000);
  rec.on_start(w, s);
  const Vec3 a(1.0, 0.6, 1.0), b(3.3, 2.6, 1.0);  // clear of obstacles, paths and markers
  s.t = 0.1;
  s.drones[0].p_WB = a;
  s.drones[3].p_WB = b;
  s.new_contacts = {{ContactKind::DroneObstacle, 0, 1},
                    {ContactKind::DroneArena, 3, -1},
                    {ContactKind::ObstacleObstacle, 0, 1}};
  rec.on_step(w, s);
  s.new_contacts.clear();
  rec.on_finish(w, s, true);
  EXPECT_EQ(rec.contact_count(ContactKind::DroneObstacle), 1);
  EXPECT_EQ(rec.contact_count(ContactKind::DroneArena), 1);
  EXPECT_EQ(rec.contact_count(ContactKind::ObstacleObstacle), 0);  // not the drones'
  ASSERT_EQ(rec.contacts().size(), 2u);
  const RgbaImage img = draw_paths_plot(w, rec, 1000, 800);
  const auto dark = [&](int x, int y) { return dark_at(img, x, y); };
  const auto [left, right, bottom] = arena_frame(img);
  ASSERT_GT(right - left, 100);
  const double ppm = (right - left) / w.arena.size.x();
  // Pure red pixels inside the frame: around A only.
  double sx = 0, sy = 0;
  int red = 0;
  for (int y = 0; y < bottom; ++y)
    for (int x = left + 2; x < right - 1; ++x) {
      const std::uint8_t* p = img.at(x, y);
      // The contact red (230, 0, 0), not the red of community beta's path (214, 38, 41).
      if (p[0] > 220 && p[1] < 12 && p[2] < 12) sx += x, sy += y, ++red;
    }
  ASSERT_GT(red, 10);
  EXPECT_NEAR(sx / red, left + a.x() * ppm, 3.0);
  EXPECT_NEAR(sy / red, bottom - a.y() * ppm, 3.0);
  // The black cross at B: dark pixels at its centre.
  int black = 0;
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx)
      black += dark(static_cast<int>(left + b.x() * ppm) + dx,
                    static_cast<int>(bottom - b.y() * ppm) + dy);
  EXPECT_GT(black, 3);
  write_png(testing::TempDir() + "/paths_contacts.png", img);
}

}  // namespace
}  // namespace cmasim::render
