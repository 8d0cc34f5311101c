// Moving AI readers: the generated maps and scenarios in tests/data/movingai/, A* against the
// files' optimal lengths and the independent Dijkstra, and malformed files.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "cmasim/planner/grid2d/grid_search.hpp"
#include "cmasim/planner/grid2d/map_generators.hpp"
#include "cmasim/planner/grid2d/movingai.hpp"
#include "cmasim/planner/verify/movingai_run.hpp"
#include "dijkstra.hpp"

namespace cmasim::planner::grid2d {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

const std::string kDir = std::string(CMASIM_SOURCE_DIR) + "/tests/data/movingai/";

class GeneratedMaps : public ::testing::TestWithParam<const char*> {};

TEST_P(GeneratedMaps, AStarMatchesEveryOptimalLengthAndTheReferenceDijkstra) {
  const std::string name = GetParam();
  MovingAiMap map;
  ParseError e;
  ASSERT_TRUE(parse_movingai_map(slurp(kDir + name + ".map"), name + ".map", map, e)) << e.format();
  std::vector<MovingAiScenario> scen;
  ASSERT_TRUE(
      parse_movingai_scen(slurp(kDir + name + ".map.scen"), name + ".map.scen", &map, scen, e))
      << e.format();
  ASSERT_GE(scen.size(), 30u);
  const OccupancyGrid grid = map.to_grid();
  EXPECT_EQ(grid.blocked_count(), std::count(map.blocked.begin(), map.blocked.end(), 1));
  for (const MovingAiScenario& s : scen) {
    const GridPath p = astar(grid, s.start, s.goal);
    ASSERT_TRUE(p.found) << "line " << s.line;
    EXPECT_NEAR(p.length, s.optimal, published_tolerance(s)) << "line " << s.line;
    const double ref = test::reference_dijkstra(
        map.width, map.height, [&](int x, int y) { return map.is_blocked(x, y); }, s.start.x,
        s.start.y, s.goal.x, s.goal.y);
    EXPECT_NEAR(p.length, ref, 1e-9) << "line " << s.line;
    const GridPath t = theta_star(grid, s.start, s.goal);
    ASSERT_TRUE(t.found);
    EXPECT_LE(t.length, p.length + 1e-9);
    EXPECT_GE(t.length, std::hypot(s.goal.x - s.start.x, s.goal.y - s.start.y) - 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Data, GeneratedMaps,
                         ::testing::Values("rooms", "random20", "random35", "random100-33"));

// The published lengths are rounded: 5 decimals in the GPPC 2013 files, single-precision sums
// in the older sets. A* (exact to ~1e-13) must match both ways written, within the stated
// tolerance, and a real error of a few times the tolerance must still be caught.
TEST(MovingAiScen, PublishedLengthsMatchWithinThePrintedPrecisionBothWaysWritten) {
  for (const char* file : {"random100-33.map.scen", "random100-33.map.float.scen"}) {
    SCOPED_TRACE(file);
    MovingAiMap map;
    std::vector<MovingAiScenario> scen;
    ParseError e;
    ASSERT_TRUE(parse_movingai_map(slurp(kDir + "random100-33.map"), "m", map, e));
    ASSERT_TRUE(parse_movingai_scen(slurp(kDir + file), file, &map, scen, e)) << e.format();
    ASSERT_EQ(scen.size(), 490u);
    GridSearcher searcher(map.to_grid());
    int exact_1e6 = 0;
    double worst = 0.0;
    for (const MovingAiScenario& s : scen) {
      ASSERT_TRUE(searcher.astar(s.start, s.goal));
      const double err = std::abs(searcher.length() - s.optimal);
      EXPECT_LE(err, published_tolerance(s)) << "line " << s.line;
      exact_1e6 += err <= 1e-6;
      worst = std::max(worst, err);
    }
    // The old check (1e-6) fails on most of them: the tolerance is what makes them pass.
    EXPECT_LT(exact_1e6, 300);
    EXPECT_GT(worst, 1e-6);
    // A published length that is wrong by 3x its tolerance is still caught.
    std::vector<MovingAiScenario> wrong(scen.begin(), scen.begin() + 10);
    for (std::size_t i = 0; i < wrong.size(); i += 2)
      wrong[i].optimal += 3 * published_tolerance(wrong[i]);
    verify::MovingAiRunOptions run;
    run.with_cma = false;
    const auto out = verify::run_movingai(map, wrong, verify::ProtocolOptions{}, run);
    for (std::size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i].astar_matches, i % 2 == 1) << i;
  }
}

TEST(MovingAiScen, PrintedUnitFollowsTheDigitsTheFilePrints) {
  MovingAiMap map{8, 1, std::vector<std::uint8_t>(8, 0)};
  ParseError e;
  const auto unit = [&](const std::string& lengths) {
    std::string text = "version 1\n";
    std::size_t pos = 0;
    while (pos < lengths.size()) {
      const std::size_t end = std::min(lengths.find(' ', pos), lengths.size());
      text += "0\tm\t8\t1\t0\t0\t4\t0\t" + lengths.substr(pos, end - pos) + "\n";
      pos = end + 1;
    }
    std::vector<MovingAiScenario> scen;
    EXPECT_TRUE(parse_movingai_scen(text, "u.scen", &map, scen, e)) << e.format();
    return scen.empty() ? -1.0 : scen.back().printed_unit;
  };
  EXPECT_DOUBLE_EQ(unit("4.00000"), 1e-5);
  EXPECT_DOUBLE_EQ(unit("4"), 1.0);
  EXPECT_DOUBLE_EQ(unit("4.00000000"), 1e-8);
  EXPECT_DOUBLE_EQ(unit("0.4e1"), 1.0);
  // The file's precision is its most precise line's: a "%.17g" file writes whole lengths as "4".
  EXPECT_DOUBLE_EQ(unit("4.4142135623730949 4"), 1e-16);
  std::vector<MovingAiScenario> scen;
  ASSERT_TRUE(
      parse_movingai_scen("version 1\n0\tm\t8\t1\t0\t0\t4\t0\t4.00000\n", "u.scen", &map, scen, e));
  EXPECT_DOUBLE_EQ(published_tolerance(scen[0]), 0.5e-5 + 4e-5);
}

TEST(MovingAiMap, ReadsPassableAndBlockedCharacters) {
  MovingAiMap m;
  ParseError e;
  ASSERT_TRUE(parse_movingai_map("type octile\r\nheight 2\r\nwidth 4\r\nmap\r\n.GS@\r\nTW.O\r\n",
                                 "m.map", m, e))
      << e.format();
  EXPECT_EQ(m.width, 4);
  EXPECT_EQ(m.height, 2);
  EXPECT_FALSE(m.is_blocked(0, 0));
  EXPECT_FALSE(m.is_blocked(1, 0));
  EXPECT_FALSE(m.is_blocked(2, 0));
  EXPECT_TRUE(m.is_blocked(3, 0));
  EXPECT_TRUE(m.is_blocked(0, 1));
  EXPECT_FALSE(m.is_blocked(2, 1));
  EXPECT_TRUE(m.is_blocked(4, 0));  // outside
}

struct BadCase {
  const char* text;
  const char* expected;  // the formatted error
};

TEST(MovingAiMap, MalformedFilesGiveFileLineColumnErrors) {
  const BadCase cases[] = {
      {"", "b.map:1:1: error: empty file, expected 'type octile'"},
      {"type tile\n", "b.map:1:1: error: expected 'type octile'"},
      {"type octile\nheight x\n", "b.map:2:8: error: not an integer"},
      {"type octile\nheight 99999\n", "b.map:2:8: error: height must be in 1..8192"},
      {"type octile\nheight 2\nwidth 0\n", "b.map:3:7: error: width must be in 1..8192"},
      {"type octile\nwidth 2\n", "b.map:2:1: error: expected 'height <value>'"},
      {"type octile\nheight 2\nwidth 3\nmop\n", "b.map:4:1: error: expected 'map'"},
      {"type octile\nheight 2\nwidth 3\nmap\n...\n..\n",
       "b.map:6:3: error: row has 2 characters, expected 3"},
      {"type octile\nheight 2\nwidth 3\nmap\n...\n",
       "b.map:6:1: error: expected 2 map rows, got 1"},
      {"type octile\nheight 1\nwidth 3\nmap\n. .\n",
       "b.map:5:2: error: unknown map character U+0020; expected one of . G S (passable) or @ O T "
       "W "
       "(blocked)"},
      // Unknown characters are errors, not silently blocked; columns count characters.
      {"type octile\nheight 1\nwidth 3\nmap\n.X.\n",
       "b.map:5:2: error: unknown map character 'X'; expected one of . G S (passable) or @ O T W "
       "(blocked)"},
      {"type octile\nheight 1\nwidth 4\nmap\n\xc3\xa9.?.\n",
       "b.map:5:1: error: unknown map character U+00E9; expected one of . G S (passable) or @ O T "
       "W (blocked)\nb.map:5:3: error: unknown map character '?'; expected one of . G S "
       "(passable) or @ O T W (blocked)"},
      {"type octile\nheight 1\nwidth 2\nmap\n.\xff\n",
       "b.map:5:2: error: invalid UTF-8 byte 0xFF; expected one of . G S (passable) or @ O T W "
       "(blocked)"},
      // Every bad row at once.
      {"type octile\nheight 3\nwidth 3\nmap\n..\n...\n....\n",
       "b.map:5:3: error: row has 2 characters, expected 3\nb.map:7:4: error: row has 4 "
       "characters, expected 3"},
      {"type octile\nheight 1\nwidth 1\nmap\n.\nextra\n",
       "b.map:6:1: error: unexpected text after the map rows"},
  };
  for (const BadCase& c : cases) {
    MovingAiMap m;
    ParseError e;
    EXPECT_FALSE(parse_movingai_map(c.text, "b.map", m, e)) << c.text;
    EXPECT_EQ(e.format(), c.expected);
  }
}

TEST(MovingAiScen, MalformedFilesGiveFileLineColumnErrors) {
  MovingAiMap map;
  ParseError e;
  ASSERT_TRUE(parse_movingai_map("type octile\nheight 2\nwidth 3\nmap\n..@\n...\n", "m", map, e));
  const BadCase cases[] = {
      {"", "b.scen:1:1: error: empty file, expected 'version 1'"},
      {"version 2\n", "b.scen:1:1: error: expected 'version 1'"},
      {"version 1\n0\tm\t3\t2\t0\t0\t1\n",
       "b.scen:2:14: error: expected 9 tab-separated fields, got 7"},
      {"version 1\n0\tm\t3\t2\tx\t0\t1\t1\t1.0\n", "b.scen:2:9: error: not an integer"},
      // Columns count characters: the map name holds a two-byte character.
      {"version 1\n0\tm\xc3\xa9\t3\t2\tx\t0\t1\t1\t1.0\n", "b.scen:2:10: error: not an integer"},
      {"version 1\n0\tm\t3\t2\t0\t0\t1\t1\tfast\n",
       "b.scen:2:17: error: not a non-negative number"},
      {"version 1\n0\tm\t3\t2\t0\t0\t5\t1\t1.0\n", "b.scen:2:13: error: x outside the map"},
      {"version 1\n0\tm\t4\t2\t0\t0\t1\t1\t1.0\n",
       "b.scen:2:5: error: map size 4x2 differs from the map's 3x2"},
      {"version 1\n0\tm\t3\t2\t2\t0\t1\t1\t1.0\n", "b.scen:2:9: error: start cell is blocked"},
      {"version 1\n0\tm\t3\t2\t0\t0\t1\t1\t1.0\t9\n", "b.scen:2:21: error: more than 9 fields"},
  };
  for (const BadCase& c : cases) {
    std::vector<MovingAiScenario> scen;
    EXPECT_FALSE(parse_movingai_scen(c.text, "b.scen", &map, scen, e)) << c.text;
    EXPECT_EQ(e.format(), c.expected);
  }
  std::vector<MovingAiScenario> scen;
  ASSERT_TRUE(parse_movingai_scen("version 1\n3\tm\t3\t2\t0\t0\t2\t1\t2.41421356\n\n", "ok.scen",
                                  &map, scen, e))
      << e.format();
  ASSERT_EQ(scen.size(), 1u);
  EXPECT_EQ(scen[0].bucket, 3);
  EXPECT_EQ(scen[0].goal, (Cell{2, 1}));
  EXPECT_DOUBLE_EQ(scen[0].optimal, 2.41421356);
  EXPECT_EQ(scen[0].line, 2);
}

TEST(MovingAiFormat, WrittenFilesReadBack) {
  MovingAiMap map{3, 2, {0, 1, 0, 0, 0, 0}};
  MovingAiMap back;
  ParseError e;
  ASSERT_TRUE(parse_movingai_map(format_movingai_map(map), "w", back, e)) << e.format();
  EXPECT_EQ(back.blocked, map.blocked);
  std::vector<MovingAiScenario> scen(1), scen_back;
  scen[0].map = "w.map";
  scen[0].map_width = 3;
  scen[0].map_height = 2;
  scen[0].goal = {2, 0};
  scen[0].optimal = 2 + std::sqrt(2.0) * 1e-3;
  ASSERT_TRUE(parse_movingai_scen(format_movingai_scen(scen), "w.scen", &back, scen_back, e));
  EXPECT_EQ(scen_back[0].optimal, scen[0].optimal);  // 17 digits round-trip exactly
}

}  // namespace
}  // namespace cmasim::planner::grid2d

namespace cmasim::planner::grid2d {
namespace {

// Scenarios side by side give every outcome bit for bit as one worker does, on a generated map
// (fresh seed) with more scenarios than workers, and a progress call per scenario.
TEST(MovingAiRun, TheOutcomesAreTheSameForAnyWorkerCount) {
  const MovingAiMap map = generate_rooms(48, 40, 7, 2, 0.4, 20261225);
  const std::vector<MovingAiScenario> scenarios = generate_scenarios(map, 9, "rooms.map", 11);
  std::vector<std::vector<verify::MovingAiOutcome>> results;
  for (const int jobs : {1, 2, 3, 16}) {
    verify::MovingAiRunOptions run;
    run.jobs = jobs;
    int calls = 0, last = 0;
    run.progress = [&](int done, int total) {
      ++calls;
      EXPECT_EQ(done, last + 1);
      EXPECT_EQ(total, 9);
      last = done;
    };
    results.push_back(verify::run_movingai(map, scenarios, verify::ProtocolOptions{}, run));
    EXPECT_EQ(calls, 9) << jobs;
  }
  for (std::size_t r = 1; r < results.size(); ++r)
    for (std::size_t i = 0; i < scenarios.size(); ++i) {
      const verify::MovingAiOutcome &a = results[0][i], &b = results[r][i];
      EXPECT_EQ(a.line, b.line);
      EXPECT_EQ(a.astar.length, b.astar.length) << r << " " << i;
      EXPECT_EQ(a.theta.length, b.theta.length) << r << " " << i;
      EXPECT_EQ(a.cma.end, b.cma.end) << r << " " << i;
      EXPECT_EQ(a.cma.length, b.cma.length) << r << " " << i;
      EXPECT_EQ(a.cma.ticks, b.cma.ticks) << r << " " << i;
      EXPECT_EQ(a.cma.end_F, b.cma.end_F) << r << " " << i;
    }
}

}  // namespace
}  // namespace cmasim::planner::grid2d
