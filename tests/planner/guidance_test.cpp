// The guidance layer against closed forms: straight-line distances in free space, the detour
// around a wall through its gap, line of sight at blocked corners, and the bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cmasim/planner/guidance.hpp"
#include "cmasim/planner/kinematic.hpp"

namespace cmasim::planner {
namespace {

ObstacleState box(const Vec3& c, const Vec3& half) {
  ObstacleState o;
  o.shape = ObstacleShape::Box;
  o.p_W = c;
  o.half_extents_O = half;
  o.bounding_radius = half.norm();
  o.fixed = true;
  return o;
}

double angle_deg(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 /
         std::numbers::pi;
}

// A tiny deterministic generator for sample points.
struct Lcg {
  std::uint64_t s = 12345;
  double next() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 11) * 0x1.0p-53;
  }
};

TEST(GuidanceGrid, RefusesPastTheCellLimitWithoutAllocating) {
  GuidanceGrid g;
  const std::string err = g.reset(Vec3::Zero(), 0.01, 4096, 4096, 2, false);
  EXPECT_NE(err.find("more than the limit"), std::string::npos) << err;
  EXPECT_TRUE(g.empty());
  const ArenaBounds arena{Vec3::Zero(), Vec3(100, 100, 20)};
  EXPECT_FALSE(g.build(arena, {}, 0.02, 0.1, 0.05, false).empty());
  EXPECT_TRUE(g.empty());
}

TEST(GuidanceGrid, InflatesTheArenaAndObstacles) {
  GuidanceGrid g;
  const ArenaBounds arena{Vec3::Zero(), Vec3(4, 4, 2)};
  const ObstacleState b = box(Vec3(2, 2, 1), Vec3(0.5, 0.5, 1.0));
  ASSERT_EQ(g.build(arena, std::span(&b, 1), 0.1, 0.3, 0.1, false), "");
  EXPECT_EQ(g.nx(), 40);
  EXPECT_EQ(g.nz(), 20);
  // A cell centre 0.25 m from the box's face is blocked, 0.35 m is free.
  EXPECT_TRUE(g.blocked(g.cell_of(Vec3(2.75, 2.05, 1.05))));
  EXPECT_FALSE(g.blocked(g.cell_of(Vec3(2.85, 2.05, 1.05))));
  // The same against the floor and a wall.
  EXPECT_TRUE(g.blocked(g.cell_of(Vec3(1.05, 1.05, 0.25))));
  EXPECT_FALSE(g.blocked(g.cell_of(Vec3(1.05, 1.05, 0.35))));
  EXPECT_TRUE(g.blocked(g.cell_of(Vec3(3.75, 0.55, 1.05))));
}

TEST(GuidanceGrid, LineOfSightNeverSlipsBetweenDiagonalBlockedCells) {
  GuidanceGrid g;
  ASSERT_EQ(g.reset(Vec3::Zero(), 1.0, 4, 4, 1, true), "");
  g.set_blocked(1, 2, 0, true);
  g.set_blocked(2, 1, 0, true);
  // (1.5, 1.5) -> (2.5, 2.5) passes exactly through the corner the two blocked cells share.
  EXPECT_FALSE(g.line_of_sight(Vec3(1.5, 1.5, 0), Vec3(2.5, 2.5, 0)));
  EXPECT_TRUE(g.line_of_sight(Vec3(0.5, 0.5, 0), Vec3(3.5, 0.5, 0)));
  EXPECT_FALSE(g.line_of_sight(Vec3(0.5, 2.5, 0), Vec3(3.5, 2.5, 0)));
}

TEST(NavigationField, InFreeSpaceDistancesAreStraightAndTheLookaheadPointsAtTheGoal) {
  GuidanceGrid g;
  const ArenaBounds arena{Vec3::Zero(), Vec3(10, 8, 4)};
  ASSERT_EQ(g.build(arena, {}, 0.2, 0.2, 0.05, false), "");
  NavigationField f;
  const Vec3 goal(8.3, 6.1, 2.2);
  ASSERT_EQ(f.reset(&g, goal), FieldStatus::Ready);
  f.settle_all();
  std::int64_t not_hard = 0;  // every cell the vehicle can be in is settled, soft ones too
  for (std::int64_t i = 0; i < g.size(); ++i) not_hard += !g.hard(i);
  EXPECT_EQ(f.settled_count(), not_hard);
  Lcg rng;
  double worst_ratio = 0.0, worst_angle = 0.0;
  for (int k = 0; k < 400; ++k) {
    const Vec3 p(0.3 + 9.4 * rng.next(), 0.3 + 7.4 * rng.next(), 0.3 + 3.4 * rng.next());
    const double straight = (goal - p).norm();
    if (straight < 0.5) continue;
    worst_ratio = std::max(worst_ratio, std::abs(f.distance_at(p) / straight - 1.0));
    Vec3 w;
    ASSERT_TRUE(f.lookahead(p, &w));
    worst_angle = std::max(worst_angle, angle_deg(w - p, goal - p));
  }
  // Tolerances: Lazy Theta* on a 6-connected grid whose parents lie at most 16 cells away is
  // within 1.5 % of the straight distance here (measured 1.44 %); the look-ahead, which also
  // tries the parent's parent, points within 5 deg of the goal (measured: within 5 deg).
  EXPECT_LT(worst_ratio, 0.02);
  EXPECT_LT(worst_angle, 6.0);
}

TEST(NavigationField, AroundAWallTheDistanceIsTheDetourThroughItsGap) {
  // Planar 10 x 10 m, a wall along x = 5 from y = 0 to y = 8 (0.2 m thick), its gap at the top.
  GuidanceGrid g;
  const ArenaBounds arena{Vec3::Zero(), Vec3(10, 10, 1)};
  const ObstacleState wall = box(Vec3(5, 4, 0.5), Vec3(0.1, 4, 0.5));
  const double inflate = 0.3;
  ASSERT_EQ(g.build(arena, std::span(&wall, 1), 0.1, inflate, 0.1, true), "");
  NavigationField f;
  const Vec3 start(2, 2, 0.5), goal(8, 2, 0.5);
  ASSERT_EQ(f.reset(&g, goal), FieldStatus::Ready);
  f.settle_all();
  // Closed form: over the top of the grown wall, P = (5, 8 + inflate). The true geodesic cuts
  // its rounded corners (shorter by < 0.05 m here) and crosses its 0.2 m flat top (longer by at
  // most 0.2 m). On the grid, the path turns at cell centres, which lie up to about two cells
  // (0.2 m) outside the grown wall at each end of its top: +0.4 m at most (measured: +0.51 in
  // all, 14.467 m, within 0.005 m of the path through those centres).
  const Vec3 top(5, 8 + inflate, 0.5);
  const double geodesic = (start - top).norm() + (top - goal).norm();
  const double got = f.distance_at(start);
  EXPECT_GT(got, geodesic - 0.05);
  EXPECT_LT(got, geodesic + 0.2 + 0.4);
  // From the start, the look-ahead leads up toward the gap, not at the goal through the wall.
  Vec3 w;
  ASSERT_TRUE(f.lookahead(start, &w));
  EXPECT_GT((w - start).y(), 0.0);
  EXPECT_TRUE(g.line_of_sight(start, w));
}

TEST(NavigationField, AFocusedSearchSettlesTheStartWithTheSameDistance) {
  GuidanceGrid g;
  const ArenaBounds arena{Vec3::Zero(), Vec3(20, 20, 1)};
  std::vector<ObstacleState> walls;
  for (int k = 0; k < 4; ++k)  // a serpentine: walls from alternating sides
    walls.push_back(box(Vec3(4.0 * (k + 1), k % 2 ? 11.5 : 8.5, 0.5), Vec3(0.2, 8.5, 0.5)));
  ASSERT_EQ(g.build(arena, walls, 0.1, 0.25, 0.1, true), "");
  const Vec3 start(1, 1, 0.5), goal(19, 19, 0.5);
  NavigationField full, lazy;
  ASSERT_EQ(full.reset(&g, goal), FieldStatus::Ready);
  full.settle_all();
  ASSERT_EQ(lazy.reset(&g, goal), FieldStatus::Ready);
  lazy.focus_on(start);
  ASSERT_TRUE(lazy.settle(g.cell_of(start)));
  EXPECT_LT(lazy.settled_count(), full.settled_count());
  EXPECT_NEAR(lazy.distance_at(start), full.distance_at(start), 0.01 * full.distance_at(start));
  // A serpentine of 4 walls: the path is far longer than the diagonal.
  EXPECT_GT(full.distance_at(start), 2.0 * (goal - start).norm());
}

TEST(GuidanceSet, SharesFieldsAndNamesBlockedAndUnreachableGoals) {
  const ArenaBounds arena{Vec3::Zero(), Vec3(10, 10, 3)};
  // A closed room (four walls) in one corner: its inside cannot be reached from outside.
  const std::vector<ObstacleState> walls = {
      box(Vec3(2, 0.5, 1.5), Vec3(2, 0.1, 1.5)), box(Vec3(2, 4, 1.5), Vec3(2, 0.1, 1.5)),
      box(Vec3(0.5, 2, 1.5), Vec3(0.1, 2, 1.5)), box(Vec3(4, 2, 1.5), Vec3(0.1, 2, 1.5))};
  std::vector<GuidanceRequest> req(4);
  for (GuidanceRequest& r : req) {
    r.start_W = Vec3(8, 8, 1.5);
    r.radius = 0.1;
    r.inflate = 0.25;
    r.cell = 0.25;
  }
  req[0].goal_W = Vec3(7, 2, 1.5);
  req[1].goal_W = Vec3(7, 2, 1.5);    // the same goal: shares the field
  req[2].goal_W = Vec3(2, 4.1, 1.5);  // inside a wall
  req[3].goal_W = Vec3(2, 2, 1.5);    // inside the closed room
  GuidanceSet set;
  const std::vector<GuidanceProblem> problems = set.build(arena, walls, req, 1LL << 30);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0].request, 2u);
  EXPECT_EQ(problems[0].kind, GuidanceProblemKind::GoalBlocked);
  EXPECT_EQ(problems[1].request, 3u);
  EXPECT_EQ(problems[1].kind, GuidanceProblemKind::Unreachable);
  EXPECT_EQ(set.grid_count(), 1u);
  EXPECT_EQ(set.field(0), set.field(1));
  EXPECT_NE(set.field(0), nullptr);
  EXPECT_EQ(set.field(2), nullptr);
  EXPECT_EQ(set.field(3), nullptr);
  // The search limit refuses a second field of the same grid before searching it.
  GuidanceSet searched;
  std::vector<GuidanceRequest> two = {req[0], req[0]};
  two[1].goal_W = Vec3(8, 2, 1.5);
  const std::int64_t cells = 40 * 40 * 12;  // the grid: 10 x 10 x 3 m at 0.25 m
  const auto over = searched.build(arena, walls, two, 1LL << 30, cells + cells / 2);
  ASSERT_EQ(over.size(), 1u);
  EXPECT_EQ(over[0].request, 1u);
  EXPECT_EQ(over[0].kind, GuidanceProblemKind::TooLarge);
  EXPECT_NE(over[0].message.find("would search more than"), std::string::npos);
  EXPECT_EQ(searched.field_count(), 1u);
  // The byte limit refuses a field before allocating it.
  GuidanceSet small;
  const auto refused = small.build(arena, walls, std::span(req).first(1), 1000);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_EQ(refused[0].kind, GuidanceProblemKind::TooLarge);
  EXPECT_EQ(small.field_count(), 0u);
}

TEST(GuidanceSet, AGoalNearerAWallThanTheMarginIsReachedStraightFromTheFreeSpace) {
  // A shelf face at x = 5; the goal 0.2 m in front of it, inside the 0.4 m grown layer but clear
  // of the 0.1 m radius: a pick location. The start stands as near the opposite wall.
  const ArenaBounds arena{Vec3::Zero(), Vec3(10, 6, 3)};
  const std::vector<ObstacleState> shelf = {box(Vec3(5.5, 3, 1.5), Vec3(0.5, 3, 1.5))};
  GuidanceRequest r;
  r.goal_W = Vec3(4.8, 3, 1.5);
  r.start_W = Vec3(0.15, 3, 1.5);
  r.radius = 0.1;
  r.inflate = 0.4;
  r.cell = 0.2;
  GuidanceSet set;
  ASSERT_TRUE(set.build(arena, shelf, std::span(&r, 1), 1LL << 30).empty());
  const NavigationField* f = set.field(0);
  ASSERT_NE(f, nullptr);
  // From the start (0.25 m deep in the wall's grown layer, which costs three times its length)
  // to the goal: the straight 4.65 m plus 2 x 0.25 m, within the grid's 2 % and a cell.
  EXPECT_NEAR(f->distance_at(r.start_W), 4.65 + 0.5, 0.02 * 5.15 + 0.2);
  for (const Vec3& p : {Vec3(4.5, 3.1, 1.5), Vec3(4.7, 2.9, 1.4), Vec3(4.0, 3.0, 1.5)}) {
    Vec3 w;
    ASSERT_TRUE(f->lookahead(p, &w));
    EXPECT_LT((w - r.goal_W).norm(), 1e-12) << p.transpose();
  }
  // The goal inside the radius is refused.
  r.goal_W = Vec3(4.95, 3, 1.5);
  GuidanceSet refused;
  const auto problems = refused.build(arena, shelf, std::span(&r, 1), 1LL << 30);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].kind, GuidanceProblemKind::GoalBlocked);
}

// A U trap with its mouth away from the goal: the straight goal term leads into it, the
// geodesic around it. Kinematic, planar, one cma vehicle.
kinematic::Result fly_u_trap(GuidanceMode mode) {
  kinematic::Scenario sc;
  sc.arena = {Vec3::Zero(), Vec3(20, 14, 1)};
  sc.planar = true;
  const double z = 0.5;
  sc.obstacles = {box(Vec3(10, 7, z), Vec3(0.2, 3, z)), box(Vec3(8, 10, z), Vec3(2.2, 0.2, z)),
                  box(Vec3(8, 4, z), Vec3(2.2, 0.2, z))};
  kinematic::Agent a;
  a.start_W = Vec3(7.5, 7, z);  // inside the U, its mouth open to -x, the goal beyond its back
  a.goal_W = Vec3(17, 7, z);
  a.radius = 0.1;
  sc.agents.push_back(a);
  PlannerConfig c = default_planner_config(PlannerType::Cma);
  c.planar = true;
  c.guidance = mode;
  sc.planners.push_back(c);
  sc.duration = 120.0;
  return kinematic::run(sc);
}

TEST(CmaGuidance, GeodesicLeavesAUTrapOnTheShortWayRound) {
  const kinematic::Result geo = fly_u_trap(GuidanceMode::Geodesic);
  ASSERT_TRUE(geo.all_arrived);
  EXPECT_EQ(geo.contact_ticks, 0);
  EXPECT_EQ(geo.agents[0].stall_ticks, 0);
  // The geodesic: out of the mouth (2.7 m back), round a corner and along the outside: about
  // 2.7 + 3.4 + 7 + 3.4 ~ 17 m; at 1 m/s with the flock terms idle, under 1.3 x that.
  EXPECT_LT(geo.makespan, 1.3 * 17.5 + 2.0);
  const kinematic::Result straight = fly_u_trap(GuidanceMode::Straight);
  EXPECT_TRUE(!straight.all_arrived || straight.makespan > geo.makespan + 5.0 ||
              straight.agents[0].stall_ticks > 0);
}

// Seeded 3D layouts nobody tuned for (point 6 of issue 24), flown kinematically by one cma
// vehicle (radius 0.06 m, a crazyflie2's bounding sphere) from the west end to the east end of a
// 24 x 14 x 3 m hall: rooms with doors, serpentine shelves, random clutter.
struct Layout {
  std::vector<ObstacleState> obstacles;
  Vec3 start, goal;
};

Layout make_layout(int kind, std::uint64_t seed) {
  Lcg rng;
  rng.s = seed * 0x9E3779B97F4A7C15ULL + 1;
  const auto u = [&](double lo, double hi) { return lo + (hi - lo) * rng.next(); };
  Layout l;
  const double W = 24, H = 14, Z = 3;
  l.start = Vec3(1.5, u(2, H - 2), u(1, 2));
  l.goal = Vec3(W - 1.5, u(2, H - 2), u(1, 2));
  if (kind == 0) {  // rooms: three walls across the hall, each with a door 1-1.6 m wide, 2 m high
    for (double x : {6.0, 12.0, 18.0}) {
      const double w = u(1.0, 1.6), y0 = u(0.5, H - 0.5 - w);
      l.obstacles.push_back(box(Vec3(x, 0.5 * y0, 0.5 * Z), Vec3(0.15, 0.5 * y0, 0.5 * Z)));
      const double y1 = y0 + w;
      l.obstacles.push_back(
          box(Vec3(x, 0.5 * (y1 + H), 0.5 * Z), Vec3(0.15, 0.5 * (H - y1), 0.5 * Z)));
      l.obstacles.push_back(box(Vec3(x, y0 + 0.5 * w, 2.5), Vec3(0.15, 0.5 * w, 0.5)));
    }
  } else if (kind == 1) {  // serpentine: 3-4 full-height shelves, gaps 2-3 m at alternating ends
    const int n = 3 + static_cast<int>(rng.next() * 2);
    bool top = rng.next() < 0.5;
    for (int k = 0; k < n; ++k, top = !top) {
      const double x = W * (k + 1) / (n + 1), gap = u(2, 3);
      const double y_lo = top ? 0.0 : gap, y_hi = top ? H - gap : H;
      l.obstacles.push_back(
          box(Vec3(x, 0.5 * (y_lo + y_hi), 0.5 * Z), Vec3(0.5, 0.5 * (y_hi - y_lo), 0.5 * Z)));
    }
  } else {  // clutter: 25 boxes 0.5-2 m, full height or floating, away from start and goal
    while (l.obstacles.size() < 25) {
      const Vec3 half(u(0.25, 1.0), u(0.25, 1.0), rng.next() < 0.5 ? 0.5 * Z : u(0.25, 0.75));
      const Vec3 c(u(3, W - 3), u(0, H), half.z() == 0.5 * Z ? 0.5 * Z : u(half.z(), Z - half.z()));
      l.obstacles.push_back(box(c, half));
    }
  }
  return l;
}

TEST(CmaGuidance, ArrivesOnFresh3DLayoutsOfEveryKind) {
  const char* names[] = {"rooms with doors", "serpentine shelves", "random clutter"};
  for (int kind = 0; kind < 3; ++kind) {
    int arrived = 0, contacts = 0, runs = 0;
    for (std::uint64_t seed = 8001; seed <= 8012; ++seed) {
      const Layout l = make_layout(kind, seed);
      kinematic::Scenario sc;
      sc.arena = {Vec3::Zero(), Vec3(24, 14, 3)};
      sc.obstacles = l.obstacles;
      kinematic::Agent a;
      a.start_W = l.start;
      a.goal_W = l.goal;
      a.radius = 0.06;
      sc.agents.push_back(a);
      sc.planners.push_back(default_planner_config(PlannerType::Cma));
      sc.duration = 200.0;
      sc.record_paths = false;
      const kinematic::Result r = kinematic::run(sc);
      ++runs;
      arrived += r.all_arrived;
      contacts += r.contact_ticks;
    }
    // Target >= 95 % (measured: 12/12 of every kind), and no contact at all.
    EXPECT_GE(arrived, 0.95 * runs) << names[kind] << ": " << arrived << "/" << runs;
    EXPECT_EQ(contacts, 0) << names[kind];
  }
}

}  // namespace
}  // namespace cmasim::planner
