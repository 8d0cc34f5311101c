// CMA flown kinematically through grid maps (verify/grid_cma.hpp): the wall test of one move,
// and on generated maps of every kind (seeds not used elsewhere) that `cma` never enters a
// blocked cell, that every run ends with its reason well before the time budget when it cannot
// arrive, and that runs are deterministic.
#include <gtest/gtest.h>

#include "cmasim/planner/grid2d/map_generators.hpp"
#include "cmasim/planner/verify/grid_cma.hpp"
#include "cmasim/planner/verify/methods.hpp"

namespace cmasim::planner::verify {
namespace {

using grid2d::MovingAiMap;
using grid2d::Vec2;

TEST(GridCma, MoveEntersWallOnlyThroughInteriorsAndCornerGaps) {
  // . @ .
  // @ . .     (row 0 at the top as in the file; y grows downwards in cells, any orientation works)
  // . . .
  MovingAiMap map{3, 3, {0, 1, 0, 1, 0, 0, 0, 0, 0}};
  GridCmaRunner r(map, cma_config(Method::Cma, ProtocolOptions{}), GridCmaOptions{});
  EXPECT_FALSE(r.move_enters_wall(Vec2(1.5, 1.5), Vec2(2.5, 2.5)));  // free cells only
  EXPECT_TRUE(r.move_enters_wall(Vec2(1.5, 1.5), Vec2(1.5, 0.9)));   // into (1, 0)
  EXPECT_FALSE(r.move_enters_wall(Vec2(1.5, 1.5), Vec2(1.5, 1.0)));  // up to its face
  EXPECT_FALSE(r.move_enters_wall(Vec2(1.2, 1.0), Vec2(1.8, 1.0)));  // along its face
  // Through the point where (0, 1) and (1, 0) touch: the zero-width gap the benchmark forbids.
  EXPECT_TRUE(r.move_enters_wall(Vec2(1.5, 1.5), Vec2(0.5, 0.5)));
  EXPECT_TRUE(r.move_enters_wall(Vec2(1.25, 1.25), Vec2(0.75, 0.75)));
  EXPECT_TRUE(r.move_enters_wall(Vec2(2.5, 2.5), Vec2(2.5, 3.2)));  // off the map
}

struct Tally {
  int runs = 0, arrived = 0;
  int ends[kGridEndCount] = {};
};

Tally fly(const MovingAiMap& map, int count, std::uint64_t seed, Method method) {
  const PlannerConfig config = cma_config(method, ProtocolOptions{});
  GridCmaOptions options;
  GridCmaRunner runner(map, config, options);
  Tally t;
  for (const grid2d::MovingAiScenario& s : grid2d::generate_scenarios(map, count, "m", seed)) {
    const GridCmaResult r = runner.run(s.start, s.goal);
    ++t.runs;
    ++t.ends[static_cast<int>(r.end)];
    t.arrived += r.reached;
    EXPECT_EQ(r.reached, r.end == GridEnd::Arrived);
    if (r.end == GridEnd::Arrived) {
      EXPECT_GE(r.length, (Vec2(s.goal.x, s.goal.y) - Vec2(s.start.x, s.start.y)).norm() - 1e-9);
    } else if (r.end == GridEnd::Stuck || r.end == GridEnd::Oscillating) {
      // Ended by the progress window, long before the time budget would have.
      EXPECT_LT(r.time, options.no_progress_s + 8.0 * 2 * (map.width + map.height) + 10.0);
      EXPECT_GE(r.time, options.no_progress_s);
    }
  }
  return t;
}

TEST(GridCma, CmaNeverEntersABlockedCellOnMapsOfEveryKind) {
  const MovingAiMap maps[] = {
      grid2d::generate_random(40, 40, 0.33, 901), grid2d::generate_random(40, 40, 0.2, 902),
      grid2d::generate_rooms(49, 49, 7, 2, 0.3, 903), grid2d::generate_maze(41, 41, 3, 904),
      grid2d::generate_maze(33, 33, 1, 905)};
  int arrived = 0, runs = 0;
  std::uint64_t seed = 910;
  for (const MovingAiMap& map : maps) {
    const Tally t = fly(map, 25, ++seed, Method::Cma);
    EXPECT_EQ(t.ends[static_cast<int>(GridEnd::Wall)], 0);
    arrived += t.arrived;
    runs += t.runs;
  }
  EXPECT_EQ(runs, 125);
  // With the geodesic guidance it arrives everywhere (measured: 125/125).
  EXPECT_GE(arrived, 0.95 * runs);
}

// Serpentine aisles: full-height walls across the map every `pitch` cells, each open at
// alternating ends by a gap of `gap` cells, the gap's side and the walls' thickness (1-2 cells)
// drawn from the seed.
MovingAiMap serpentine(int width, int height, int pitch, int gap, std::uint64_t seed) {
  MovingAiMap m{width, height, std::vector<std::uint8_t>(std::size_t(width) * height, 0)};
  std::uint64_t s = seed;
  const auto next = [&] {  // SplitMix64
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  };
  bool top = next() & 1;
  for (int x = pitch; x < width - 2; x += pitch, top = !top) {
    const int thick = 1 + static_cast<int>(next() % 2);
    for (int t = 0; t < thick && x + t < width; ++t)
      for (int y = 0; y < height; ++y)
        if (top ? y < height - gap : y >= gap) m.blocked[std::size_t(y) * width + x + t] = 1;
  }
  return m;
}

// Point 6 of issue 24: arrival on layouts nobody tuned for. Rooms with doors, serpentine aisles
// and random clutter, at seeds used nowhere else (7001-7012): >= 95 % of the runs of each kind
// arrive, none ends in a wall. Measured: 100 % on every kind.
TEST(GridCma, ArrivesOnFreshLayoutsOfEveryKind) {
  struct Kind {
    const char* name;
    std::vector<MovingAiMap> maps;
  };
  std::vector<Kind> kinds(3);
  kinds[0].name = "rooms with doors";
  kinds[1].name = "serpentine aisles";
  kinds[2].name = "random clutter";
  for (std::uint64_t k = 0; k < 4; ++k) {
    kinds[0].maps.push_back(grid2d::generate_rooms(61, 45, 9, 2, 0.25, 7001 + k));
    kinds[1].maps.push_back(serpentine(60, 30, 6 + int(k), 2 + int(k % 2), 7005 + k));
    kinds[2].maps.push_back(grid2d::generate_random(50, 50, 0.2 + 0.05 * double(k), 7009 + k));
  }
  for (const Kind& kind : kinds) {
    int arrived = 0, runs = 0, walls = 0;
    std::uint64_t seed = 7100;
    for (const MovingAiMap& map : kind.maps) {
      const Tally t = fly(map, 10, ++seed, Method::Cma);
      arrived += t.arrived;
      runs += t.runs;
      walls += t.ends[static_cast<int>(GridEnd::Wall)];
    }
    EXPECT_EQ(runs, 40) << kind.name;
    EXPECT_GE(arrived, 0.95 * runs) << kind.name << ": " << arrived << "/" << runs;
    EXPECT_EQ(walls, 0) << kind.name;
  }
}

TEST(GridCma, ThePublishedRuleIsReportedWhenItCutsThroughWalls) {
  // cma-paper has no surface guard: it is expected to enter walls, and that must be visible.
  const Tally t = fly(grid2d::generate_random(40, 40, 0.33, 920), 20, 921, Method::CmaPaper);
  EXPECT_GT(t.ends[static_cast<int>(GridEnd::Wall)], 0);
}

TEST(GridCma, RunsAreDeterministicAndTheRunnerIsReusable) {
  const MovingAiMap map = grid2d::generate_rooms(40, 40, 6, 2, 0.5, 930);
  const auto scen = grid2d::generate_scenarios(map, 3, "m", 931);
  GridCmaOptions options;
  options.keep_path = true;
  GridCmaRunner a(map, cma_config(Method::Cma, ProtocolOptions{}), options);
  GridCmaRunner b(map, cma_config(Method::Cma, ProtocolOptions{}), options);
  const GridCmaResult first = a.run(scen[0].start, scen[0].goal);
  a.run(scen[1].start, scen[1].goal);
  const GridCmaResult again = a.run(scen[0].start, scen[0].goal);
  const GridCmaResult other = b.run(scen[0].start, scen[0].goal);
  EXPECT_EQ(first.path_F, again.path_F);
  EXPECT_EQ(first.path_F, other.path_F);
  EXPECT_EQ(first.end, other.end);
  EXPECT_EQ(first.ticks, other.ticks);
  EXPECT_EQ(static_cast<int>(first.path_F.size()), first.ticks + 1 + (first.reached ? 1 : 0));
}

}  // namespace
}  // namespace cmasim::planner::verify
