// Sweep specs: each cell's values land at their own key of the world, whatever the key (the
// top-level name, nested keys, neighbours), and values are compared by what they mean.
#include <gtest/gtest.h>

#include "cmasim/sweep/sweep.hpp"
#include "helpers.hpp"

namespace cmasim::sweep {
namespace {

using testing::all_messages;
using testing::scratch;
using testing::write_spec;

std::unique_ptr<Sweep> load_valid(const std::string& spec, Diagnostics& d) {
  auto s = Sweep::load(spec, d);
  if (s && !s->validate(1, 1, d)) return nullptr;
  return s;
}

bool has_line(const std::string& yaml, const std::string& line) {
  return ("\n" + yaml + "\n").find("\n" + line + "\n") != std::string::npos;
}

TEST(SweepValues, TheTopLevelNameIsSweptIntoEachRun) {
  const auto dir = scratch("values-name");
  const std::string spec =
      write_spec(dir, "s.yaml", "worlds: [tiny.yaml]\ngrid: {name: [alpha, beta]}\nseeds: [1]\n");
  Diagnostics d;
  auto s = load_valid(spec, d);
  ASSERT_TRUE(s) << all_messages(d);
  ASSERT_EQ(s->run_count(), 2);
  // Twice each: the trees are built again for every use, and no use may change another's.
  for (int pass = 0; pass < 2; ++pass) {
    EXPECT_TRUE(has_line(s->run_world_yaml(0), "name: alpha")) << s->run_world_yaml(0);
    EXPECT_TRUE(has_line(s->run_world_yaml(1), "name: beta")) << s->run_world_yaml(1);
    EXPECT_TRUE(has_line(s->run_world_yaml(1), "duration: 4")) << s->run_world_yaml(1);
  }
}

TEST(SweepValues, NestedAndNeighbouringKeysEachKeepTheirValue) {
  const auto dir = scratch("values-nested");
  // name and seed's neighbour duration at the top, two neighbours in planner, a list entry's
  // key, a key the world leaves out, and a point.
  const std::string spec = write_spec(dir, "s.yaml", R"(worlds: [tiny.yaml]
grid:
  name: [alpha, beta]
  duration: [2, 3]
  planner.vmax: [0.5, 0.7]
  planner.rate: [24, 48]
  communities.0.count: [1, 2]
  planner.weights.cohesion: [0.25]
points:
  - {name: gamma, planner.rate: 12}
seeds: [1]
)");
  Diagnostics d;
  auto s = load_valid(spec, d);
  ASSERT_TRUE(s) << all_messages(d);
  ASSERT_EQ(s->run_count(), 2 * 2 * 2 * 2 * 2 + 1);
  for (int i = 0; i < s->run_count(); ++i) {
    const RunInfo& r = s->run(i);
    const std::string w = s->run_world_yaml(i);
    if (i < 32) {
      EXPECT_TRUE(has_line(w, "name: " + r.values[0])) << i << "\n" << w;
      EXPECT_TRUE(has_line(w, "duration: " + r.values[1])) << i << "\n" << w;
      EXPECT_NE(w.find("vmax: " + r.values[2]), std::string::npos) << i << "\n" << w;
      EXPECT_NE(w.find("rate: " + r.values[3]), std::string::npos) << i << "\n" << w;
      EXPECT_NE(w.find("count: " + r.values[4]), std::string::npos) << i << "\n" << w;
      EXPECT_NE(w.find("cohesion: 0.25"), std::string::npos) << i << "\n" << w;
    } else {
      EXPECT_TRUE(has_line(w, "name: gamma")) << w;
      EXPECT_TRUE(has_line(w, "duration: 4")) << w;
      EXPECT_NE(w.find("rate: 12"), std::string::npos) << w;
      EXPECT_NE(w.find("vmax: 1.0"), std::string::npos) << w;
    }
  }
  // The worlds differ as their cells do.
  EXPECT_NE(s->run_world_yaml(0), s->run_world_yaml(16));
}

TEST(SweepValues, AProblemOfASecondKeyIsReportedAtThatKeysValue) {
  const auto dir = scratch("values-second");
  const std::string spec = write_spec(dir, "s.yaml", R"(worlds: [tiny.yaml]
grid:
  name: [alpha, beta]
  duration: [2, -3]
  planner.vmax: [1, -2]
seeds: [1]
)");
  Diagnostics d;
  auto s = Sweep::load(spec, d);
  ASSERT_TRUE(s) << all_messages(d);
  EXPECT_FALSE(s->validate(1, 1, d));
  const std::string all = all_messages(d);
  EXPECT_NE(all.find(spec + ":4:17: error: 'duration' must be > 0 s, got -3"), std::string::npos)
      << all;
  EXPECT_NE(all.find(spec + ":5:21: error: 'planner.vmax' must be in (0, 100] m/s, got -2"),
            std::string::npos)
      << all;
  EXPECT_EQ(all.find("tiny.yaml:"), std::string::npos) << all;
}

TEST(SweepValues, ValuesThatMeanTheSameAreDuplicates) {
  const auto dir = scratch("values-dup");
  const std::string spec = write_spec(dir, "s.yaml", R"(worlds: [tiny.yaml]
grid:
  planner.vmax: [1, 0.5, 1.0]
  arena.size: [[6, 4, 3], [6.0, 4, 3e0]]
  render: [{width: 64, height: 48}, {height: 48, width: 64}]
seeds: [1]
)");
  Diagnostics d;
  EXPECT_FALSE(Sweep::load(spec, d));
  const std::string all = all_messages(d);
  EXPECT_NE(all.find(spec + ":3:26: error: the value 1.0 is given twice for 'planner.vmax': it "
                            "means the same as 1 (3:18)"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find(spec + ":4:27: error: the value [6.0, 4, 3e0] is given twice"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find(spec + ":5:37: error: the value {height: 48, width: 64} is given twice"),
            std::string::npos)
      << all;
}

TEST(SweepValues, QuotedNumbersAreTextAndMayNotBeWrittenLikeANumber) {
  const auto dir = scratch("values-text");
  // "1" is the string 1, not the number: not a duplicate of 1, but written alike in sweep.csv.
  const std::string spec = write_spec(dir, "s.yaml", R"(worlds: [tiny.yaml]
grid:
  name: [a1, "1", 1]
seeds: [1]
)");
  Diagnostics d;
  EXPECT_FALSE(Sweep::load(spec, d));
  const std::string all = all_messages(d);
  EXPECT_NE(
      all.find(spec + ":3:19: error: the value 1 for 'name' is written like the one at 3:14 "),
      std::string::npos)
      << all;
  EXPECT_EQ(all.find("given twice"), std::string::npos) << all;
}

TEST(SweepValues, APointThatRepeatsAGridCellIsAnError) {
  const auto dir = scratch("values-point");
  const std::string spec = write_spec(dir, "s.yaml", R"(worlds: [tiny.yaml]
grid: {planner.vmax: [0.5, 1], planner.type: [cma]}
points:
  - {planner.type: cma, planner.vmax: 1.0}
  - {planner.vmax: 2}
  - {planner.vmax: 2.0}
seeds: [1]
)");
  Diagnostics d;
  EXPECT_FALSE(Sweep::load(spec, d));
  const std::string all = all_messages(d);
  EXPECT_NE(all.find(spec + ":4:5: error: this point repeats a cell of the grid (2:7)"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find(spec + ":6:5: error: this point repeats the point (5:5)"), std::string::npos)
      << all;
}

TEST(SweepValues, AnAliasBombIsRefusedAtTheAlias) {
  const auto dir = scratch("values-bomb");
  // 10^7 numbers in 300 bytes: refused by the parser's node bound, which counts each alias as
  // the nodes it repeats, before any walk of the tree.
  const std::string spec = write_spec(dir, "s.yaml", R"(worlds: [tiny.yaml]
grid:
  planner.vmax: [&a [1,1,1,1,1,1,1,1,1,1], &b [*a,*a,*a,*a,*a,*a,*a,*a,*a,*a], &c [*b,*b,*b,*b,*b,*b,*b,*b,*b,*b], &d [*c,*c,*c,*c,*c,*c,*c,*c,*c,*c], &e [*d,*d,*d,*d,*d,*d,*d,*d,*d,*d], &f [*e,*e,*e,*e,*e,*e,*e,*e,*e,*e], [*f,*f,*f,*f,*f,*f,*f,*f,*f,*f]]
seeds: [1]
)");
  Diagnostics d;
  EXPECT_FALSE(Sweep::load(spec, d));
  const std::string all = all_messages(d);
  EXPECT_NE(all.find(spec + ":3:225: error: this YAML alias takes the sweep spec past 2000000 YAML "
                            "nodes"),
            std::string::npos)
      << all;
}

// Within the parser's bound, aliases still make a value of 10^6 nodes, which every run would
// copy and walk: a value is refused past 10 000 nodes, at the value (the input sweep_spec_fuzz
// found taking > 5 s).
TEST(SweepValues, AValueOfMoreThanTenThousandNodesIsRefusedAtTheValue) {
  const auto dir = scratch("values-big");
  const std::string spec = write_spec(dir, "s.yaml", R"(worlds: [tiny.yaml]
grid:
  planner.vmax: [&a [1,1,1,1,1,1,1,1,1,1], &b [*a], &c [*b,*b,*b,*b,*b,*b,*b,*b,*b,*b], &d [*c,*c,*c,*c,*c,*c,*c,*c,*c,*c], &e [*d,*d,*d,*d,*d,*d,*d,*d,*d,*d], &f [*e,*e,*e,*e,*e,*e,*e,*e,*e,*e], [*f,*f,*f,*f,*f,*f,*f,*f,*f,*f]]
seeds: [1]
points:
  - {planner.vmax: [*f, *f]}
)");
  Diagnostics d;
  EXPECT_FALSE(Sweep::load(spec, d));
  const std::string all = all_messages(d);
  EXPECT_NE(all.find(spec + ":3:197: error: this value holds more than 10000 YAML nodes"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find(spec + ":6:20: error: this value holds more than 10000 YAML nodes"),
            std::string::npos)
      << all;
}

// 10^5 cells load (no timing here: bench/sweep measures 10^6), and past the bound on runs
// loaded one by one, a bad value is still found where it was written.
TEST(SweepValues, ManyCellsLoadAndEveryValueIsChecked) {
  const auto dir = scratch("values-many");
  std::string a, b;
  for (int i = 0; i < 400; ++i) a += (i ? ", " : "") + std::to_string(1 + i);
  for (int i = 0; i < 250; ++i) b += (i ? ", " : "") + std::to_string(0.5 + i / 1000.0);
  const std::string spec = write_spec(dir, "s.yaml",
                                      "worlds: [tiny.yaml]\ngrid:\n  communities.0.count: [" + a +
                                          "]\n  planner.vmax: [" + b + ", -3]\nseeds: [1]\n");
  Diagnostics d;
  auto s = Sweep::load(spec, d);
  ASSERT_TRUE(s) << all_messages(d);
  EXPECT_EQ(s->run_count(), 400 * 251);
  EXPECT_FALSE(s->validate(1, 1, d));
  EXPECT_NE(all_messages(d).find(":4:"), std::string::npos) << all_messages(d);
  EXPECT_NE(all_messages(d).find("must be in (0, 100] m/s, got -3"), std::string::npos)
      << all_messages(d);
}

// Found by tests/fuzz/sweep_spec_fuzz: a range without `from` read the missing key, which
// threw from yaml-cpp (exit 1, "invalid node") instead of an error at the spec's line.
TEST(SweepValues, ASeedRangeWithoutFromIsAnErrorAtItsPlace) {
  const auto dir = scratch("values-seed-range");
  const std::string spec =
      write_spec(dir, "s.yaml", "worlds: [tiny.yaml]\nseeds: {fro+: 1, to: 3}\n");
  Diagnostics d;
  EXPECT_FALSE(Sweep::load(spec, d));
  const std::string all = all_messages(d);
  EXPECT_NE(all.find(spec + ":2:9: error: unknown key 'fro+' in 'seeds'"), std::string::npos)
      << all;
  EXPECT_NE(all.find(spec + ":2:8: error: 'seeds' as a range needs whole numbers from and to"),
            std::string::npos)
      << all;
}

}  // namespace
}  // namespace cmasim::sweep
