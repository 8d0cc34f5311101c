// The figures of `cmasim verify` (cli/verify_plot.cpp), drawn with the renderer's chart.
#include "verify_plot.hpp"

#include <gtest/gtest.h>

#include <set>

#include "cmasim/planner/verify/protocol.hpp"

namespace cmasim::cli {
namespace {

namespace v = planner::verify;

int count(const render::RgbaImage& img, const render::Rgba& c, int x0 = 0, int x1 = -1) {
  if (x1 < 0) x1 = img.width;
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = x0; x < x1; ++x) {
      const std::uint8_t* p = img.at(x, y);
      n += p[0] == c[0] && p[1] == c[1] && p[2] == c[2];
    }
  return n;
}

TEST(MethodStyle, EveryPlannerIsDistinguishable) {
  std::set<std::array<std::uint8_t, 4>> colors;
  for (const v::Method m : v::kAllMethods) {
    const render::LineStyle s = method_style(m);
    colors.insert(s.color);
    const bool raw = m == v::Method::CmaRaw || m == v::Method::CmaPaperRaw;
    EXPECT_EQ(s.dash_px > 0.0, raw) << v::to_string(m);  // optimizations off: dashed
    EXPECT_NE(s.marker, render::Marker::None) << v::to_string(m);
    EXPECT_GT(s.thickness_px, 0);
  }
  EXPECT_EQ(colors.size(), v::kAllMethods.size());
}

TEST(VerifyFigure, DrawsEveryPlannerInBothCharts) {
  std::vector<v::Summary> summaries;
  for (int n = 1; n <= 3; ++n) {
    for (const v::Method m : v::kAllMethods) {
      v::Summary s;
      s.obstacles = n;
      s.method = m;
      s.runs = s.reached = 4;
      const double k = static_cast<double>(m);
      s.length = {4, 220.0 + k + n, 219.0 + k + n, 222.0 + k + n};  // count, mean, min, max
      s.vs_astar = {4, 0.5 * k - 1.0, 0.5 * k - 1.5, 0.5 * k - 0.5};
      summaries.push_back(s);
    }
  }
  const render::RgbaImage img = verify_figure(summaries, "test");
  EXPECT_EQ(img.width, 1400);
  EXPECT_EQ(img.height, 600);
  for (const v::Method m : v::kAllMethods) {
    const render::Rgba c = method_style(m).color;
    EXPECT_GT(count(img, c, 0, 590), 100) << v::to_string(m);  // lengths
    if (m != v::Method::AStar) {
      EXPECT_GT(count(img, c, 590, 1180), 100) << v::to_string(m);  // deviation from A*
    }
    EXPECT_GT(count(img, c, 1180, 1400), 10) << v::to_string(m);  // legend
  }
}

TEST(FieldFigure, DrawsObstaclesAndPathsAndStacksPanels) {
  v::ProtocolOptions o;
  const v::InstanceResult r = v::run_instance(v::figure4_instance(o, 5.0), o, true);
  const std::vector<v::Method> methods(v::kAllMethods.begin(), v::kAllMethods.end());
  const render::RgbaImage one = field_figure({{&r, "one"}}, o, methods);
  EXPECT_EQ(one.width, 1000);
  // 240 x 180 cm at ~3.9 px/cm, plus axes, title and legend.
  EXPECT_GT(one.height, 700);
  EXPECT_LT(one.height, 1100);
  EXPECT_GT(count(one, {90, 90, 90, 255}), 300);     // the 5 cm square: ~19 x 19 px
  EXPECT_GT(count(one, {200, 200, 200, 255}), 300);  // grown by the clearance around it
  EXPECT_GT(count(one, method_style(v::Method::Optimum).color), 600);  // ~850 px of path
  std::set<std::array<std::uint8_t, 3>> colors;
  for (int y = 0; y < one.height; ++y)
    for (int x = 0; x < one.width; ++x) {
      const std::uint8_t* p = one.at(x, y);
      colors.insert({p[0], p[1], p[2]});
    }
  EXPECT_GE(colors.size(), 12u);  // 7 planners, start, goal, obstacles, ink, grid, white
  const render::RgbaImage two =
      field_figure({{&r, "one"}, {&r, "zoom", {100, 80}, {140, 100}}}, o, methods);
  EXPECT_EQ(two.width, 1000);
  // The zoom is 2:1, so its plot is about half as high as the 4:3 field's.
  EXPECT_GT(two.height, one.height + 300);
  EXPECT_LT(two.height, 2 * one.height);
}

// A path that touches an obstacle is drawn as such (issue 25: example.png listed cma-paper as
// shorter than the optimum while it crossed obstacles, unmarked): its points inside a grown
// obstacle are magenta crosses; and the whole-field view grows to take in a path that leaves
// the field, so no path runs off the plot.
TEST(FieldFigure, MarksContactsAndShowsEveryPath) {
  v::ProtocolOptions o;
  v::InstanceResult r = v::run_instance(v::figure4_instance(o, 5.0), o, true);
  const std::vector<v::Method> methods = {v::Method::Cma, v::Method::Optimum};
  const render::Rgba magenta{230, 0, 230, 255};
  const render::RgbaImage clean = field_figure({{&r, "clean"}}, o, methods);
  EXPECT_EQ(count(clean, magenta), 0);
  // Straight through the first square, then 30 cm below the field's edge.
  ASSERT_FALSE(r.instance.squares.empty());
  const v::Vec2 c = r.instance.squares[0].center_F;
  std::vector<v::Vec2>& path = r.methods[static_cast<std::size_t>(v::Method::Cma)].path_F;
  path = {r.instance.start_F, c - v::Vec2(1, 0),     c,
          c + v::Vec2(1, 0),  v::Vec2(c.x(), -30.0), r.instance.goal_F};
  const render::RgbaImage bad = field_figure({{&r, "bad"}}, o, methods);
  EXPECT_GT(count(bad, magenta), 20);         // three crosses (and one in the legend)
  EXPECT_GT(bad.height, clean.height + 100);  // 30 cm more at ~3.9 px/cm
}

}  // namespace
}  // namespace cmasim::cli
