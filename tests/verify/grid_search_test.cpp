// A*, Theta* and the visibility graph on hand-made fields with closed-form optimal lengths.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cmasim/planner/grid2d/grid_search.hpp"
#include "cmasim/planner/grid2d/visibility_graph.hpp"

namespace cmasim::planner::grid2d {
namespace {

constexpr double kSqrt2 = std::numbers::sqrt2;

TEST(GrowSquare, ZeroRadiusIsTheSquareItself) {
  const ConvexPolygon p = grow_square({Vec2(1, 2), 0.5}, 0.0, 8);
  ASSERT_EQ(p.vertices_F.size(), 4u);
  EXPECT_TRUE(p.vertices_F[0].isApprox(Vec2(1.5, 1.5)));
  EXPECT_TRUE(p.vertices_F[2].isApprox(Vec2(0.5, 2.5)));
}

TEST(GrowSquare, CircumscribesTheRoundedSquareWithinTheStatedOvershoot) {
  const Square sq{Vec2(0, 0), 2.0};
  const double r = 3.0;
  for (const int n : {1, 4, 8}) {
    const ConvexPolygon p = grow_square(sq, r, n);
    ASSERT_EQ(p.vertices_F.size(), 4u * n);
    const double eps = arc_overshoot(r, n);
    // Every vertex lies exactly eps outside the rounded square (distance r + eps from the
    // square), and every edge's midpoint touches it (distance r): circumscribed.
    for (std::size_t i = 0; i < p.vertices_F.size(); ++i) {
      const auto dist_to_square = [&](const Vec2& q) {
        const Vec2 d = (q.cwiseAbs() - Vec2(2.0, 2.0)).cwiseMax(0.0);
        return d.norm();
      };
      const Vec2& a = p.vertices_F[i];
      const Vec2& b = p.vertices_F[(i + 1) % p.vertices_F.size()];
      EXPECT_NEAR(dist_to_square(a), r + eps, 1e-12);
      EXPECT_NEAR(dist_to_square(0.5 * (a + b)), r, 1e-12);
    }
  }
  EXPECT_NEAR(arc_overshoot(1.0, 8), 1.0 / std::cos(std::numbers::pi / 32) - 1.0, 1e-15);
}

TEST(SegmentEnters, RunningAlongAnEdgeOrTouchingAVertexIsAllowed) {
  const ConvexPolygon sq = grow_square({Vec2(0, 0), 1.0}, 0.0, 1);
  EXPECT_FALSE(segment_enters(sq, Vec2(-3, 1), Vec2(3, 1), 1e-9));  // along the top edge
  EXPECT_FALSE(segment_enters(sq, Vec2(0, 2), Vec2(2, 0), 1e-9));   // touches corner (1,1)
  EXPECT_TRUE(segment_enters(sq, Vec2(-3, 0.5), Vec2(3, 0.5), 1e-9));
  EXPECT_TRUE(segment_enters(sq, Vec2(-1, -1), Vec2(1, 1), 1e-9));  // diagonal through it
  EXPECT_FALSE(segment_enters(sq, Vec2(2, 2), Vec2(3, 5), 1e-9));
}

TEST(GridSearch, EmptyGridLengthsAreOctileForAStarAndEuclideanForThetaStar) {
  const OccupancyGrid grid(50, 40, 2.0);  // 2 cm cells: lengths scale by the cell size
  const Cell s{3, 4};
  for (const Cell g : {Cell{3, 30}, Cell{40, 4}, Cell{30, 31}, Cell{45, 12}}) {
    const double dx = g.x - s.x, dy = g.y - s.y;
    const double oct =
        std::max(std::abs(dx), std::abs(dy)) + (kSqrt2 - 1) * std::min(std::abs(dx), std::abs(dy));
    EXPECT_NEAR(astar(grid, s, g).length, 2.0 * oct, 1e-12);
    EXPECT_NEAR(theta_star(grid, s, g).length, 2.0 * std::hypot(dx, dy), 1e-9);
  }
}

// Square [40, 60]^2 (clearance 0) on a 100 x 100 field of 1 cm cells, start and goal at the
// centres of cells (10, 50) and (89, 50). By hand: A* must climb to row 60 (the first free row
// above) before column 40, so 19 + 10 sqrt2 to cell (39, 60), 21 along row 60 to (60, 60) and
// 19 + 10 sqrt2 down again: 59 + 20 sqrt2. The optimum bends at the corners (40, 60), (60, 60):
// 2 sqrt(29.5^2 + 9.5^2) + 20.
struct OneSquare : ::testing::Test {
  std::vector<ConvexPolygon> polys{grow_square({Vec2(50, 50), 10.0}, 0.0, 8)};
  OccupancyGrid grid = rasterize(100, 100, 1.0, polys);
  Cell s{10, 50}, g{89, 50};
};

TEST_F(OneSquare, RasterBlocksExactlyTheCellsInsideTheSquare) {
  EXPECT_EQ(grid.blocked_count(), 400);
  EXPECT_TRUE(grid.blocked(40, 40));
  EXPECT_TRUE(grid.blocked(59, 59));
  EXPECT_FALSE(grid.blocked(39, 50));
  EXPECT_FALSE(grid.blocked(50, 60));
}

TEST_F(OneSquare, AStarMatchesTheHandDerivedDetour) {
  const GridPath p = astar(grid, s, g);
  ASSERT_TRUE(p.found);
  EXPECT_NEAR(p.length, 59 + 20 * kSqrt2, 1e-12);
}

TEST_F(OneSquare, VisibilityGraphMatchesTheCornerPath) {
  const VisibilityPath p =
      visibility_shortest_path(polys, grid.center(s), grid.center(g), Vec2(0, 0), Vec2(100, 100));
  ASSERT_TRUE(p.found);
  EXPECT_NEAR(p.length, 2 * std::hypot(29.5, 9.5) + 20, 1e-9);
  ASSERT_EQ(p.points_F.size(), 4u);
  EXPECT_TRUE(p.points_F[1].isApprox(Vec2(40, 60)));
}

TEST_F(OneSquare, ThetaStarLiesBetweenTheOptimumAndAStar) {
  const GridPath t = theta_star(grid, s, g);
  ASSERT_TRUE(t.found);
  const double optimum = 2 * std::hypot(29.5, 9.5) + 20;
  EXPECT_GE(t.length, optimum - 1e-9);
  EXPECT_LE(t.length, 59 + 20 * kSqrt2);
  // Theta* bends at cell centres next to the corners: within one cell of the optimum.
  EXPECT_LT(t.length, optimum + 1.0);
}

TEST(VisibilityGraph, StraightLineWhenNothingIsInTheWay) {
  std::vector<ConvexPolygon> polys{grow_square({Vec2(50, 80), 5.0}, 2.0, 8)};
  const VisibilityPath p =
      visibility_shortest_path(polys, Vec2(3, 4), Vec2(93, 44), Vec2(0, 0), Vec2(100, 100));
  ASSERT_TRUE(p.found);
  EXPECT_NEAR(p.length, std::hypot(90.0, 40.0), 1e-12);
}

// Square of half side h at the origin grown by r, start (-L, 0), goal (L, 0). The exact path:
// tangent from the start to the corner circle at (-h, h), arc up to the top, the top side 2h,
// and the same again mirrored: 2 (sqrt(d^2 - r^2) + r a) + 2h, where d is the distance from the
// start to the circle's centre and a the tangent's angle above the horizontal.
double exact_rounded_detour(double L, double h, double r) {
  const Vec2 c(-h, h), st(-L, 0);
  const double d = (c - st).norm();
  const double a = std::atan2(c.y() - st.y(), c.x() - st.x()) + std::asin(r / d);
  return 2 * (std::sqrt(d * d - r * r) + r * a) + 2 * h;
}

TEST(VisibilityGraph, GrownSquareDetourIsNeverShorterAndWithinTheOvershootBound) {
  const double L = 60, h = 5, r = 8;
  const double exact = exact_rounded_detour(L, h, r);
  for (const int n : {2, 8, 16}) {
    std::vector<ConvexPolygon> polys{grow_square({Vec2(0, 0), h}, r, n)};
    const VisibilityPath p =
        visibility_shortest_path(polys, Vec2(-L, 0), Vec2(L, 0), Vec2(-100, -100), Vec2(100, 100));
    ASSERT_TRUE(p.found);
    // Never shorter; longer by at most the overshoot times the total turning (here < pi).
    EXPECT_GE(p.length, exact - 1e-9) << n;
    EXPECT_LE(p.length, exact + std::numbers::pi * arc_overshoot(r, n)) << n;
  }
}

TEST(VisibilityGraph, BlockedGapForcesTheLongWayAndWallsAreRespected) {
  // A wall of overlapping squares from below the floor up to y = 89 leaves only a gap at the
  // top; the path must go through it, not around outside the field. (Obstacles are open sets:
  // squares that merely touch each other or the field's edge leave a zero-width seam.)
  std::vector<ConvexPolygon> polys;
  for (int k = 0; k < 10; ++k) polys.push_back(grow_square({Vec2(50, 3 + 9 * k), 5.0}, 0.0, 1));
  const VisibilityPath p =
      visibility_shortest_path(polys, Vec2(10, 10), Vec2(90, 10), Vec2(0, 0), Vec2(100, 100));
  ASSERT_TRUE(p.found);
  const double expected = 2 * std::hypot(35.0, 79.0) + 10;  // over corners (45,89) and (55,89)
  EXPECT_NEAR(p.length, expected, 1e-9);
  // Close the gap: no path inside the field.
  polys.push_back(grow_square({Vec2(50, 94.5), 6.0}, 0.0, 1));
  EXPECT_FALSE(
      visibility_shortest_path(polys, Vec2(10, 10), Vec2(90, 10), Vec2(0, 0), Vec2(100, 100))
          .found);
  const OccupancyGrid grid = rasterize(100, 100, 1.0, polys);
  EXPECT_FALSE(astar(grid, {10, 10}, {90, 10}).found);
  EXPECT_FALSE(theta_star(grid, {10, 10}, {90, 10}).found);
}

TEST(GridSearch, NoCornerCuttingBetweenDiagonalNeighbours) {
  OccupancyGrid grid(3, 3, 1.0);
  grid.set_blocked(1, 0, true);
  grid.set_blocked(0, 1, true);
  grid.set_blocked(1, 1, true);
  grid.set_blocked(2, 1, true);
  // (0,0) is boxed in: its only way out would cut a corner.
  EXPECT_FALSE(astar(grid, {0, 0}, {2, 2}).found);
  OccupancyGrid g2(3, 2, 1.0);
  g2.set_blocked(1, 0, true);
  // (0,0) -> (2,0) cannot squeeze diagonally past (1,0): up, across, down = 1 + 2 sqrt2? No:
  // (0,0)->(0,1) 1, (0,1)->(1,1) 1, (1,1)->(2,1) 1, (2,1)->(2,0) 1: corner rule forbids diagonals
  // next to (1,0), so 4.
  EXPECT_NEAR(astar(g2, {0, 0}, {2, 0}).length, 4.0, 1e-12);
  EXPECT_FALSE(line_of_sight(g2, {0, 0}, {2, 0}));
  EXPECT_NEAR(theta_star(g2, {0, 0}, {2, 0}).length, 4.0, 1e-12);
}

TEST(LineOfSight, ThroughACornerNeedsBothSideCellsFree) {
  OccupancyGrid grid(4, 4, 1.0);
  EXPECT_TRUE(line_of_sight(grid, {0, 0}, {3, 3}));
  grid.set_blocked(2, 1, true);
  EXPECT_FALSE(line_of_sight(grid, {0, 0}, {3, 3}));  // passes the corner of (2,1)
  EXPECT_TRUE(line_of_sight(grid, {0, 0}, {0, 3}));
  EXPECT_FALSE(line_of_sight(grid, {0, 1}, {3, 1}));
  EXPECT_TRUE(line_of_sight(grid, {0, 3}, {3, 2}));
}

}  // namespace
}  // namespace cmasim::planner::grid2d
