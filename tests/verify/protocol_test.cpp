// The verification protocol: instance generation, the ordering optimum <= Theta* <= A* on
// random instances, feasibility of every grid path, and CMA in kinematic mode.
#include <gtest/gtest.h>

#include <cmath>

#include "cmasim/planner/grid2d/visibility_graph.hpp"
#include "cmasim/planner/verify/methods.hpp"
#include "cmasim/planner/verify/statistics.hpp"

namespace cmasim::planner::verify {
namespace {

PlannerConfig cma_defaults() {
  return default_planner_config(PlannerType::Cma);
}

TEST(Rng, IsDeterministicAndUniformInTheUnitInterval) {
  Rng a(42, {1, 2}), b(42, {1, 2}), c(42, {1, 3});
  double sum = 0;
  bool differs = false;
  for (int i = 0; i < 10000; ++i) {
    const double u = a.uniform();
    EXPECT_EQ(u, b.uniform());
    differs |= u != c.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_TRUE(differs);
  EXPECT_NEAR(sum / 10000, 0.5, 0.01);  // 5 sigma of the mean of 10^4 uniforms is 0.0144
}

TEST(Protocol, PaperSettingHasEveryInstanceInsideTheFieldWithFreeEnds) {
  const ProtocolOptions o;  // the paper's setting
  const std::vector<Instance> a = generate_instances(o, cma_defaults());
  ASSERT_EQ(a.size(), 4u * 5u * 3u);
  const std::vector<Instance> b = generate_instances(o, cma_defaults());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Instance& in = a[i];
    EXPECT_EQ(static_cast<int>(in.squares.size()), in.obstacles);
    EXPECT_EQ(in.start_F, b[i].start_F);
    for (std::size_t k = 0; k < in.squares.size(); ++k) {
      const Square& s = in.squares[k];
      EXPECT_EQ(s.center_F, b[i].squares[k].center_F);
      EXPECT_DOUBLE_EQ(2 * s.half, 5.0);
      EXPECT_GE(s.center_F.x() - s.half, 0.0);
      EXPECT_LE(s.center_F.y() + s.half, 180.0);
    }
    // Crossing at mid-height; trial 0 is nominal, later trials within the jitter.
    EXPECT_NEAR(in.start_F.x(), 10.5, 1e-12);
    EXPECT_NEAR(in.goal_F.x(), 230.5, 1e-12);
    EXPECT_LE(std::abs(in.start_F.y() - 90.5), o.jitter + 1.0);
    EXPECT_EQ(in.start_F.y(), in.goal_F.y());
    if (in.trial == 0) {
      EXPECT_EQ(in.start_F.y(), 90.5);
    }
    const grid2d::OccupancyGrid grid = instance_grid(in, o);
    EXPECT_FALSE(grid.blocked(grid.cell_of(in.start_F).x, grid.cell_of(in.start_F).y));
    EXPECT_FALSE(grid.blocked(grid.cell_of(in.goal_F).x, grid.cell_of(in.goal_F).y));
  }
  // Trials of one placement differ (the jitter), and share the obstacles.
  EXPECT_EQ(a[0].squares[0].center_F, a[1].squares[0].center_F);
  EXPECT_NE(a[0].start_F.y(), a[1].start_F.y());
}

// Every grid path must be feasible in the continuous field: no segment enters a grown obstacle.
void expect_feasible(const std::vector<Vec2>& path, const std::vector<grid2d::ConvexPolygon>& g) {
  for (std::size_t i = 1; i < path.size(); ++i)
    for (const grid2d::ConvexPolygon& p : g)
      ASSERT_FALSE(grid2d::segment_enters(p, path[i - 1], path[i], 1e-9))
          << "segment " << i << " of " << path.size();
}

void check_ordering(const ProtocolOptions& o, int expected_instances) {
  const std::vector<Instance> inst = generate_instances(o, cma_defaults());
  ASSERT_EQ(static_cast<int>(inst.size()), expected_instances);
  for (const Instance& in : inst) {
    const MethodResult a = run_method(Method::AStar, in, o, true);
    const MethodResult t = run_method(Method::ThetaStar, in, o, true);
    const MethodResult v = run_method(Method::Optimum, in, o, true);
    ASSERT_TRUE(a.reached && t.reached && v.reached);
    EXPECT_LE(v.length, t.length + 1e-9) << in.obstacles << "/" << in.placement << "/" << in.trial;
    EXPECT_LE(t.length, a.length + 1e-9) << in.obstacles << "/" << in.placement << "/" << in.trial;
    EXPECT_GE(v.length, (in.goal_F - in.start_F).norm() - 1e-9);
    const std::vector<grid2d::ConvexPolygon> grown = grown_obstacles(in, o);
    expect_feasible(a.path_F, grown);
    expect_feasible(t.path_F, grown);
    expect_feasible(v.path_F, grown);
  }
}

TEST(Ordering, OptimumThetaStarAStarOnRandomPairsInThePaperField) {
  ProtocolOptions o;
  o.pairs = PairMode::Random;
  o.min_obstacles = 3;
  o.max_obstacles = 6;
  o.placements = 2;
  o.trials = 2;
  o.size_min = 5;
  o.size_max = 30;
  o.seed = 7;
  check_ordering(o, 4 * 2 * 2);
}

TEST(Ordering, OptimumThetaStarAStarOnAHardFieldWithCoarseCells) {
  ProtocolOptions o;
  o.pairs = PairMode::Random;
  o.min_obstacles = 20;
  o.max_obstacles = 20;
  o.placements = 3;
  o.trials = 2;
  o.size_min = 10;
  o.size_max = 60;
  o.cell = 2.0;
  o.clearance = 4.0;
  o.arc_segments = 4;
  o.seed = 3;
  check_ordering(o, 6);
}

TEST(Statistics, DeviationsAndCountsFollowTheirDefinitions) {
  InstanceResult r;
  r.instance.obstacles = 2;
  for (const Method m : kAllMethods) {
    MethodResult mr;
    mr.method = m;
    mr.reached = true;
    mr.length = 100.0;
    r.methods.push_back(mr);
  }
  r.methods[static_cast<int>(Method::AStar)].length = 200.0;
  r.methods[static_cast<int>(Method::Optimum)].length = 160.0;
  r.methods[static_cast<int>(Method::Cma)].length = 202.0;
  r.methods[static_cast<int>(Method::CmaRaw)].reached = false;
  const std::vector<Summary> s = summarize({r, r});
  ASSERT_EQ(s.size(), kAllMethods.size());
  const Summary& cma = s[static_cast<int>(Method::Cma)];
  EXPECT_EQ(cma.runs, 2);
  EXPECT_EQ(cma.reached, 2);
  EXPECT_NEAR(cma.vs_astar.mean, 1.0, 1e-12);
  EXPECT_NEAR(cma.vs_optimum.mean, 26.25, 1e-12);
  EXPECT_EQ(s[static_cast<int>(Method::CmaRaw)].stalled, 2);
  EXPECT_EQ(s[static_cast<int>(Method::CmaRaw)].length.count, 0);
  EXPECT_EQ(ordering_violations({r}, 1e-9), 1);  // theta* 100 < optimum 160
}

TEST(Cma, FliesStraightOnAnEmptyFieldAndRoundsOneObstacle) {
  ProtocolOptions o;
  Instance empty;
  empty.start_F = Vec2(10.5, 90.5);
  empty.goal_F = Vec2(230.5, 90.5);
  for (const Method m : {Method::Cma, Method::CmaPaper, Method::CmaRaw}) {
    const MethodResult r = run_method(m, empty, o, true);
    ASSERT_TRUE(r.reached) << to_string(m);
    EXPECT_NEAR(r.length, 220.0, 1e-6) << to_string(m);
    EXPECT_EQ(r.path_F.back(), empty.goal_F);
  }
  const Instance one = figure4_instance(o, 5.0);
  const MethodResult v = run_method(Method::Optimum, one, o, false);
  for (const Method m : {Method::Cma, Method::CmaPaper}) {
    const MethodResult r = run_method(m, one, o, false);
    ASSERT_TRUE(r.reached) << to_string(m);
    EXPECT_GT(r.length, v.length) << to_string(m);  // nothing beats the optimum
    EXPECT_LT(r.length, 1.1 * v.length) << to_string(m);
  }
}

}  // namespace
}  // namespace cmasim::planner::verify

namespace cmasim::planner::verify {
namespace {

// The acceptance measurement of the study (docs/verify.md): in the paper's setting, mean CMA
// deviation from A* within -0.5% .. +1.5% at every obstacle count with 100% success, `cma`
// at most +2% above the optimum on average and +5% in the worst run, and the ordering.
TEST(Acceptance, PaperSettingReproducesThePublishedBand) {
  const ProtocolOptions o;
  std::vector<InstanceResult> results;
  for (const Instance& in : generate_instances(o, cma_config(Method::Cma, o)))
    results.push_back(run_instance(in, o, false));
  ASSERT_EQ(results.size(), 60u);
  EXPECT_EQ(ordering_violations(results, 1e-9), 0);
  for (const Summary& s : summarize(results)) {
    if (s.method != Method::Cma && s.method != Method::CmaPaper) continue;
    SCOPED_TRACE(std::string(to_string(s.method)) + " at " + std::to_string(s.obstacles));
    EXPECT_EQ(s.reached, s.runs);
    EXPECT_GE(s.vs_astar.mean, -0.5);
    EXPECT_LE(s.vs_astar.mean, 1.5);
    if (s.method == Method::Cma) {
      EXPECT_LE(s.vs_optimum.mean, 2.0);
      EXPECT_LE(s.vs_optimum.max, 5.0);
    }
  }
}

}  // namespace
}  // namespace cmasim::planner::verify
