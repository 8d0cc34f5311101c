// The fast GridSearcher against the original one-shot A* / Theta* (reference_grid_search.hpp):
// plain A* and Theta* with identical lengths, cells and expansion counts, and jump point search
// (astar()) with identical lengths along a valid path, on the shipped maps and on generated maps
// of every kind, with one searcher reused across all queries; and its line of sight against the
// free function.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "cmasim/planner/grid2d/grid_search.hpp"
#include "cmasim/planner/grid2d/map_generators.hpp"
#include "cmasim/planner/grid2d/movingai.hpp"
#include "grid_path_checks.hpp"
#include "reference_grid_search.hpp"

namespace cmasim::planner::grid2d {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void expect_same_as_reference(const MovingAiMap& map, const std::vector<MovingAiScenario>& scen) {
  const OccupancyGrid grid = map.to_grid();
  GridSearcher searcher(grid);
  for (const TieBreak tie : {TieBreak::LargerG, TieBreak::SmallerG}) {
    for (const MovingAiScenario& s : scen) {
      SCOPED_TRACE(testing::Message() << "start " << s.start.x << "," << s.start.y << " goal "
                                      << s.goal.x << "," << s.goal.y);
      const GridPath a = test::reference::astar(grid, s.start, s.goal, tie);
      ASSERT_EQ(searcher.plain_astar(s.start, s.goal, tie), a.found);
      EXPECT_EQ(searcher.length(), a.length);  // bit for bit
      EXPECT_EQ(searcher.cells(), a.cells);
      EXPECT_EQ(searcher.expanded(), a.expanded);
      // Jump point search: the same length bit for bit (every optimal path has the same
      // straight and diagonal move counts, summed the same way), along a valid grid path.
      ASSERT_EQ(searcher.astar(s.start, s.goal, tie), a.found);
      EXPECT_EQ(searcher.length(), a.length);
      if (a.found) test::expect_valid_grid_path(grid, searcher.cells(), s.start, s.goal);
      EXPECT_LE(searcher.expanded(), a.expanded);
      const GridPath t = test::reference::theta_star(grid, s.start, s.goal, tie);
      ASSERT_EQ(searcher.theta_star(s.start, s.goal, tie), t.found);
      EXPECT_EQ(searcher.length(), t.length);
      EXPECT_EQ(searcher.cells(), t.cells);
      EXPECT_EQ(searcher.expanded(), t.expanded);
    }
  }
}

TEST(GridSearcher, EqualsTheOriginalImplementationOnTheShippedMaps) {
  const std::string dir = std::string(CMASIM_SOURCE_DIR) + "/tests/data/movingai/";
  for (const char* name : {"rooms", "random20", "random35", "random100-33"}) {
    SCOPED_TRACE(name);
    MovingAiMap map;
    std::vector<MovingAiScenario> scen;
    ParseError e;
    ASSERT_TRUE(parse_movingai_map(slurp(dir + name + ".map"), name, map, e)) << e.format();
    ASSERT_TRUE(parse_movingai_scen(slurp(dir + name + ".map.scen"), name, &map, scen, e))
        << e.format();
    if (scen.size() > 120) scen.resize(120);
    expect_same_as_reference(map, scen);
  }
}

TEST(GridSearcher, EqualsTheOriginalImplementationOnGeneratedMapsOfEveryKind) {
  // Seeds and sizes not used for the shipped data.
  const MovingAiMap maps[] = {generate_maze(97, 83, 4, 5), generate_maze(64, 64, 1, 6),
                              generate_random(90, 70, 0.33, 21), generate_random(60, 60, 0.1, 22),
                              generate_rooms(100, 80, 9, 2, 0.4, 23)};
  std::uint64_t seed = 100;
  for (const MovingAiMap& map : maps) {
    SCOPED_TRACE(testing::Message() << map.width << "x" << map.height);
    expect_same_as_reference(map, generate_scenarios(map, 40, "g.map", ++seed));
  }
}

TEST(GridSearcher, UnreachableAndBlockedEndpoints) {
  MovingAiMap map{5, 3, std::vector<std::uint8_t>(15, 0)};
  for (int y = 0; y < 3; ++y) map.blocked[y * 5 + 2] = 1;  // a wall across the middle
  GridSearcher s(map.to_grid());
  EXPECT_FALSE(s.astar({0, 0}, {4, 2}));
  EXPECT_FALSE(s.theta_star({0, 0}, {4, 2}));
  EXPECT_FALSE(s.astar({2, 1}, {0, 0}));  // blocked start
  EXPECT_FALSE(s.astar({0, 0}, {9, 0}));  // outside
  EXPECT_TRUE(s.astar({0, 0}, {1, 2}));   // and it still works afterwards
  EXPECT_DOUBLE_EQ(s.length(), 1 + std::sqrt(2.0));
}

TEST(GridSearcher, LineOfSightEqualsTheFreeFunction) {
  const MovingAiMap map = generate_random(40, 30, 0.2, 77);
  const OccupancyGrid grid = map.to_grid();
  GridSearcher s(grid);
  int visible = 0;
  for (int a = 0; a < 40 * 30; a += 7)
    for (int b = 0; b < 40 * 30; b += 11) {
      const Cell ca{a % 40, a / 40}, cb{b % 40, b / 40};
      const bool los = line_of_sight(grid, ca, cb);
      EXPECT_EQ(s.line_of_sight(ca, cb), los);
      visible += los;
    }
  EXPECT_GT(visible, 100);  // both outcomes are exercised
}

}  // namespace
}  // namespace cmasim::planner::grid2d
