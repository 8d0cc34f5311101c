// The grid searches on random maps of several sizes, densities and kinds that nothing was tuned
// on: jump point search (GridSearcher::astar) against the independent Dijkstra (dijkstra.hpp)
// and plain A*, along valid grid paths; Theta* with and without landmarks along valid any-angle
// paths, between the straight line and the A* optimum; the bit-packed line of sight against the
// cell walk.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "cmasim/planner/grid2d/grid_search.hpp"
#include "cmasim/planner/grid2d/map_generators.hpp"
#include "dijkstra.hpp"
#include "grid_path_checks.hpp"

namespace cmasim::planner::grid2d {
namespace {

// SplitMix64, for start/goal pairs between any two free cells (reachable or not).
struct Rng {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  int below(int n) { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }
};

struct Query {
  Cell start, goal;
};

// Pairs from the largest component (reachable) and pairs of any two free cells.
std::vector<Query> queries(const MovingAiMap& map, int count, std::uint64_t seed) {
  std::vector<Query> out;
  for (const MovingAiScenario& s : generate_scenarios(map, count, "r", seed))
    out.push_back({s.start, s.goal});
  Rng rng{seed * 31 + 7};
  std::vector<Cell> free;
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x)
      if (!map.is_blocked(x, y)) free.push_back({x, y});
  for (int i = 0; i < count && !free.empty(); ++i)
    out.push_back({free[rng.below(static_cast<int>(free.size()))],
                   free[rng.below(static_cast<int>(free.size()))]});
  return out;
}

std::vector<MovingAiMap> untuned_maps() {
  std::vector<MovingAiMap> maps;
  std::uint64_t seed = 4001;
  for (int round = 0; round < 2; ++round)  // two seeds of each
    for (const auto& [w, h] : {std::pair{17, 23}, std::pair{64, 48}, std::pair{120, 90}})
      for (const double density : {0.0, 0.05, 0.2, 0.35, 0.45})
        maps.push_back(generate_random(w, h, density, ++seed));
  maps.push_back(generate_maze(81, 67, 1, ++seed));
  maps.push_back(generate_maze(130, 100, 3, ++seed));
  maps.push_back(generate_maze(161, 129, 15, ++seed));
  maps.push_back(generate_rooms(95, 77, 6, 1, 0.3, ++seed));
  maps.push_back(generate_rooms(140, 120, 13, 4, 0.6, ++seed));
  return maps;
}

TEST(JumpPointSearch, EqualsDijkstraAndPlainAStarOnUntunedMaps) {
  int reachable = 0, unreachable = 0;
  long jps_total = 0, plain_total = 0;  // expansions (per query, either may be the larger)
  std::uint64_t seed = 900;
  for (const MovingAiMap& map : untuned_maps()) {
    SCOPED_TRACE(testing::Message() << map.width << "x" << map.height);
    const OccupancyGrid grid = map.to_grid();
    GridSearcher searcher(grid);
    for (const Query& q : queries(map, 25, ++seed)) {
      SCOPED_TRACE(testing::Message() << "start " << q.start.x << "," << q.start.y << " goal "
                                      << q.goal.x << "," << q.goal.y);
      const double ref = test::reference_dijkstra(
          map.width, map.height, [&](int x, int y) { return map.is_blocked(x, y); }, q.start.x,
          q.start.y, q.goal.x, q.goal.y);
      ASSERT_EQ(searcher.astar(q.start, q.goal), ref >= 0);
      if (ref < 0) {
        ++unreachable;
        continue;
      }
      ++reachable;
      const double jps = searcher.length();
      const int jps_expanded = searcher.expanded();
      EXPECT_NEAR(jps, ref, 1e-9 * (1 + ref));
      EXPECT_EQ(test::expect_valid_grid_path(grid, searcher.cells(), q.start, q.goal), jps);
      ASSERT_TRUE(searcher.plain_astar(q.start, q.goal));
      EXPECT_EQ(searcher.length(), jps);  // bit for bit
      jps_total += jps_expanded;
      plain_total += searcher.expanded();
    }
  }
  EXPECT_GT(reachable, 500);
  EXPECT_GT(unreachable, 20);  // the dense maps split into components
  EXPECT_LT(jps_total, plain_total);
  std::printf("jump point search: %d paths, %ld expansions against plain A*'s %ld\n", reachable,
              jps_total, plain_total);
}

// The bit-packed line of sight (rows and columns of 64-bit words, several words per line on the
// wider maps) against the free function's cell walk, on random pairs of cells (free or not).
TEST(GridSearcherLineOfSight, EqualsTheWalkOnUntunedMaps) {
  int visible = 0, hidden = 0;
  Rng rng{77};
  for (const MovingAiMap& map : untuned_maps()) {
    const OccupancyGrid grid = map.to_grid();
    const GridSearcher searcher(grid);
    for (int i = 0; i < 2000; ++i) {
      const Cell a{rng.below(map.width), rng.below(map.height)};
      const Cell b{rng.below(map.width), rng.below(map.height)};
      const bool los = line_of_sight(grid, a, b);
      ASSERT_EQ(searcher.line_of_sight(a, b), los) << map.width << "x" << map.height << ": " << a.x
                                                   << "," << a.y << " -> " << b.x << "," << b.y;
      (los ? visible : hidden) += 1;
    }
  }
  EXPECT_GT(visible, 5000);  // both outcomes are exercised
  EXPECT_GT(hidden, 5000);
}

// Theta* with and without landmarks (GridSearcher::build_landmarks): every path along sight lines,
// with the length of its segments, no shorter than the straight line and no longer than the A*
// optimum (the bound docs/verify.md derives). The landmark heuristic orders the expansions
// differently, so its paths may differ from the classic ones: measured here, the printed line.
TEST(ThetaStar, ValidAnyAnglePathsWithinTheBoundsWithAndWithoutLandmarks) {
  int compared = 0, differ = 0;
  double worst = 0.0, sum = 0.0;
  long classic_expanded = 0, landmark_expanded = 0;
  std::uint64_t seed = 1900;
  for (const MovingAiMap& map : untuned_maps()) {
    SCOPED_TRACE(testing::Message() << map.width << "x" << map.height);
    const OccupancyGrid grid = map.to_grid();
    GridSearcher classic(grid), landmark(grid), again(grid);
    landmark.build_landmarks(4);
    again.build_landmarks(4);
    ASSERT_EQ(landmark.landmarks(), 4);
    for (const Query& q : queries(map, 25, ++seed)) {
      SCOPED_TRACE(testing::Message() << "start " << q.start.x << "," << q.start.y << " goal "
                                      << q.goal.x << "," << q.goal.y);
      const bool reached = classic.astar(q.start, q.goal);
      const double optimal = classic.length();
      ASSERT_EQ(classic.theta_star(q.start, q.goal), reached);
      ASSERT_EQ(landmark.theta_star(q.start, q.goal), reached);
      if (!reached) continue;
      const double straight = std::hypot(q.goal.x - q.start.x, q.goal.y - q.start.y);
      for (const GridSearcher* s : {&classic, &landmark}) {
        EXPECT_NEAR(test::expect_valid_any_angle_path(grid, s->cells(), q.start, q.goal),
                    s->length(), 1e-9 * (1 + s->length()));
        EXPECT_GE(s->length(), straight - 1e-9);
        EXPECT_LE(s->length(), optimal + 1e-9);
      }
      // Deterministic: a second searcher with the same landmarks, bit for bit.
      ASSERT_TRUE(again.theta_star(q.start, q.goal));
      EXPECT_EQ(again.length(), landmark.length());
      EXPECT_EQ(again.cells(), landmark.cells());
      EXPECT_EQ(again.expanded(), landmark.expanded());
      classic_expanded += classic.expanded();
      landmark_expanded += landmark.expanded();
      const double excess = landmark.length() / classic.length() - 1;
      worst = std::max(worst, std::abs(excess));
      sum += excess;
      differ += landmark.length() != classic.length();
      ++compared;
    }
  }
  EXPECT_GT(compared, 500);
  EXPECT_LT(landmark_expanded, classic_expanded);
  std::printf(
      "theta* with landmarks: %d paths, %d of another length, mean %+.4f%%, largest |%.4f%%|; "
      "%ld against %ld expansions\n",
      compared, differ, 100 * sum / compared, 100 * worst, landmark_expanded, classic_expanded);
}

}  // namespace
}  // namespace cmasim::planner::grid2d
