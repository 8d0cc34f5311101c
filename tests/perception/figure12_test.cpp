// Fig. 12: the observed area of a 5 x 5 cm obstacle against the analytic surface.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cmasim/perception/figure12.hpp"

namespace cmasim::perception {
namespace {

TEST(Figure12, IdealSensorFollowsTheAnalyticSurfaceWithinThreePercent) {
  Figure12Options o;
  o.cell = 0.30;  // 8 x 6 cells: quick; `cmasim verify --figure12` runs the full grid
  o.subpixel = 3;
  const auto cells = figure12(o);
  ASSERT_EQ(cells.size(), 48u);
  double peak = 0.0;
  int in_view = 0;
  for (const Figure12Cell& c : cells) {
    if (!c.in_view) continue;
    ++in_view;
    EXPECT_TRUE(c.detected);
    EXPECT_NEAR(c.ratio / c.analytic, 1.0, 0.03) << c.x << "," << c.y;
    EXPECT_NEAR(c.ratio / c.issue_form, 1.0, 0.04) << c.x << "," << c.y;
    peak = std::max(peak, c.ratio);
  }
  EXPECT_GE(in_view, 30);
  EXPECT_LE(peak, 1.53);
  EXPECT_GT(peak, 1.2);
}

TEST(Figure12, PaperLikeSurfacePeaksBetweenOnePointEightAndTwoPointFive) {
  Figure12Options o;
  o.cell = 0.30;
  o.subpixel = 2;
  o.paper_like = true;
  double peak = 0.0;
  for (const Figure12Cell& c : figure12(o))
    if (c.in_view) peak = std::max(peak, c.ratio);
  EXPECT_GE(peak, 1.8);
  EXPECT_LE(peak, 2.5);
}

TEST(Figure12, ExactFormAndIssueForm) {
  EXPECT_DOUBLE_EQ(figure12_exact(0, 0, 0.05, 1.94, 1.97), 1.0);
  EXPECT_DOUBLE_EQ(figure12_exact(0.02, -0.01, 0.05, 1.94, 1.97), 1.0);  // no side face seen
  const double k2 = 1 - 1.94 * 1.94 / (1.97 * 1.97);
  EXPECT_NEAR(figure12_exact(1.0, 0.5, 0.05, 1.94, 1.97), 1 + (0.975 + 0.475) * k2 / 0.1, 1e-12);
  EXPECT_NEAR(
      figure12_issue_form(1.0, 0.5, 0.05, 1.94, 1.97) - figure12_exact(1.0, 0.5, 0.05, 1.94, 1.97),
      k2 * 0.05 / 0.1, 1e-12);
}

}  // namespace
}  // namespace cmasim::perception
