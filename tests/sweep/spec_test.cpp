// Sweep specs: parsing, every error at its file:line:col (the world loader's own checks on the
// changed tree included), the plan's order and its stable hashes.
#include <gtest/gtest.h>

#include "cmasim/sweep/sweep.hpp"
#include "helpers.hpp"

namespace cmasim::sweep {
namespace {

using testing::all_messages;
using testing::scratch;
using testing::write_spec;

std::unique_ptr<Sweep> load(const std::string& path, Diagnostics& d) {
  auto s = Sweep::load(path, d);
  if (s) s->validate(1, 1, d);
  return s;
}

TEST(SweepSpec, PlanIsWorldsTimesGridTimesSeedsInOrder) {
  const auto dir = scratch("plan");
  const std::string spec = write_spec(dir, "s.yaml", R"(worlds: [tiny.yaml]
grid:
  planner.type: [cma, straight, astar-intervals]
  planner.vmax: [0.5, 1]
seeds: {from: 3, to: 6}
metrics: [success, path_ratio]
)");
  Diagnostics d;
  auto s = load(spec, d);
  ASSERT_TRUE(s) << all_messages(d);
  EXPECT_FALSE(d.has_errors()) << all_messages(d);
  ASSERT_EQ(s->run_count(), 3 * 2 * 4);
  EXPECT_EQ(s->parameters(), (std::vector<std::string>{"planner.type", "planner.vmax"}));
  // The last key varies fastest, seeds fastest of all.
  EXPECT_EQ(s->run(0).values, (std::vector<std::string>{"cma", "0.5"}));
  EXPECT_EQ(s->run(0).seed, 3u);
  EXPECT_EQ(s->run(3).seed, 6u);
  EXPECT_EQ(s->run(4).values, (std::vector<std::string>{"cma", "1"}));
  EXPECT_EQ(s->run(8).values, (std::vector<std::string>{"straight", "0.5"}));
  EXPECT_EQ(s->run(23).values, (std::vector<std::string>{"astar-intervals", "1"}));
  // The world each run simulates carries the values and the seed.
  const std::string w = s->run_world_yaml(9);
  EXPECT_NE(w.find("type: straight"), std::string::npos) << w;
  EXPECT_NE(w.find("vmax: 0.5"), std::string::npos) << w;
  EXPECT_NE(w.find("seed: 4"), std::string::npos) << w;
}

TEST(SweepSpec, CellHashesAreStableAndIgnoreOrderAndComments) {
  const auto dir = scratch("hash");
  const std::string a = write_spec(dir, "a.yaml", R"(worlds: [tiny.yaml]
grid: {planner.vmax: [0.5], planner.type: [straight]}
seeds: [7]
)");
  const std::string b = write_spec(dir, "b.yaml", R"(# the same cell, keys the other way round
seeds: [7]
grid:
  planner.type: [straight]   # a comment
  planner.vmax: [0.5]
worlds: tiny.yaml
)");
  Diagnostics d;
  auto sa = load(a, d), sb = load(b, d);
  ASSERT_TRUE(sa && sb) << all_messages(d);
  EXPECT_EQ(sa->run(0).hash, sb->run(0).hash);
  EXPECT_EQ(sa->fingerprint(), sb->fingerprint());
  // Pinned: the name of a run's directory must not change between versions or machines
  // (SHA-256 of "cmasim-sweep-cell-1\n9:tiny.yaml\n12:planner.type=8:straight\n
  // 12:planner.vmax=3:0.5\nseed=7\n", first 16 hex digits).
  EXPECT_EQ(sa->run(0).hash, "f595c073b193d318");
  EXPECT_EQ(sa->run(0).hash.size(), 16u);
}

TEST(SweepSpec, FingerprintFollowsTheWorldFileContents) {
  const auto dir = scratch("fp");
  const std::string spec = write_spec(dir, "s.yaml", "worlds: [tiny.yaml]\nseeds: [1, 2]\n");
  Diagnostics d;
  const std::string before = load(spec, d)->fingerprint();
  { std::ofstream(dir / "tiny.yaml", std::ios::app) << "# only a comment\n"; }
  EXPECT_EQ(load(spec, d)->fingerprint(), before);
  { std::ofstream(dir / "tiny.yaml", std::ios::app) << "render: {fps: 10}\n"; }
  EXPECT_NE(load(spec, d)->fingerprint(), before);
}

struct BadSpec {
  const char* name;
  const char* text;
  const char* expected;  // a substring of the diagnostics, with its file:line:col
};

class SweepSpecErrors : public ::testing::TestWithParam<BadSpec> {};

TEST_P(SweepSpecErrors, AreReportedAtTheirLineAndColumn) {
  const auto dir = scratch(std::string("bad-") + GetParam().name);
  const std::string spec = write_spec(dir, "bad.yaml", GetParam().text);
  Diagnostics d;
  auto s = Sweep::load(spec, d);
  bool ok = s != nullptr;
  if (s) ok = s->validate(1, 1, d);
  EXPECT_FALSE(ok);
  const std::string all = all_messages(d);
  const std::string want = (dir / "bad.yaml").string() + ":" + GetParam().expected;
  EXPECT_NE(all.find(want), std::string::npos) << "wanted: " << want << "\ngot:\n" << all;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SweepSpecErrors,
    ::testing::Values(
        BadSpec{"top_key", "worlds: [tiny.yaml]\nseeds: [1]\ngird: {planner.vmax: [1]}\n",
                "3:1: error: unknown key 'gird' in the sweep spec (did you mean 'grid'?)"},
        // The world loader's own check, on the tree with the spec's key in it.
        BadSpec{"unknown_path", "worlds: [tiny.yaml]\nseeds: [1]\ngrid:\n  planner.vmaxx: [1, 2]\n",
                "4:3: error: unknown planner key 'vmaxx'; did you mean 'vmax'?"},
        BadSpec{"rejected_value",
                "worlds: [tiny.yaml]\nseeds: [1]\ngrid:\n  planner.vmax: [1, -2]\n",
                "4:21: error: 'planner.vmax' must be in (0, 100] m/s, got -2"},
        BadSpec{"rejected_in_list",
                "worlds: [tiny.yaml]\nseeds: [1]\ngrid:\n  arena.size: [[6, 4, 3], [6, -4, 3]]\n",
                "4:31: error: 'size' must be in (0, 1e+06] m, got -4"},
        BadSpec{"empty_grid", "worlds: [tiny.yaml]\nseeds: [1]\ngrid: {}\n",
                "3:7: error: the grid is empty"},
        BadSpec{"empty_values", "worlds: [tiny.yaml]\nseeds: [1]\ngrid: {planner.vmax: []}\n",
                "3:22: error: 'planner.vmax' has no values"},
        BadSpec{"index", "worlds: [tiny.yaml]\nseeds: [1]\ngrid: {communities.3.count: [1]}\n",
                "3:8: error: 'communities.3.count' does not fit tiny.yaml: 'communities' has 1 "
                "entries"},
        BadSpec{"metric", "worlds: [tiny.yaml]\nseeds: [1]\nmetrics: [succes]\n",
                "3:11: error: unknown metric 'succes' (did you mean 'success'?)"},
        BadSpec{"seeds", "worlds: [tiny.yaml]\nseeds: [1, x, 1]\n",
                "2:12: error: a seed must be a whole number"},
        BadSpec{"no_world", "worlds: [nowhere.yaml]\nseeds: [1]\n",
                "1:10: note: the world named here"},
        BadSpec{"syntax", "worlds: [tiny.yaml\nseeds: [1]\n", "2:"},
        // Found by the loader in the world file; the note names the spec's value.
        BadSpec{"count_too_big",
                "worlds: [tiny.yaml]\nseeds: [1]\npoints:\n  - {communities.0.count: 100000}\n",
                "4:27: note: in run 0 (tiny.yaml, communities.0.count = 100000, seed 1)"}),
    [](const ::testing::TestParamInfo<BadSpec>& p) { return std::string(p.param.name); });

TEST(SweepSpec, EveryProblemIsReportedOnce) {
  const auto dir = scratch("once");
  const std::string spec = write_spec(dir, "s.yaml", R"(worlds: [tiny.yaml]
grid:
  planner.vmax: [-1, 1]
  planner.rate: [48, 24]
seeds: {from: 1, to: 5}
)");
  Diagnostics d;
  auto s = Sweep::load(spec, d);
  ASSERT_TRUE(s);
  EXPECT_FALSE(s->validate(1, 1, d));
  // vmax -1 breaks 10 runs; it is one problem.
  int errors = 0;
  for (const Diagnostic& x : d.all()) errors += x.severity == Severity::Error;
  EXPECT_EQ(errors, 1) << all_messages(d);
}

}  // namespace
}  // namespace cmasim::sweep
