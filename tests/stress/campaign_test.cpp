// Campaigns: results do not depend on the job count or on sharding, failing trials come back
// as world files that reproduce them, and interruption keeps a valid, incomplete report.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cmasim/recording/run.hpp"
#include "cmasim/spec/world_loader.hpp"
#include "cmasim/stress/campaign.hpp"

namespace cmasim::stress {
namespace {

namespace fs = std::filesystem;

// Small trials (a short body-step budget) so campaigns take seconds.
CampaignOptions small_campaign(const std::string& name, int trials, std::uint64_t seed) {
  CampaignOptions o;
  o.info.seed = seed;
  o.info.trials = trials;
  o.ranges.body_step_budget = 3e4;
  o.ranges.min_duration = 0.2;
  o.ranges.max_duration = 1.0;
  o.ranges.max_obstacles = 200;
  o.ranges.max_drones = 20;
  o.info.rerun_every = 3;
  o.out_dir = ::testing::TempDir() + "cmasim_campaign_" + name;
  fs::remove_all(o.out_dir);
  return o;
}

nlohmann::json without_timing(const Report& r) {
  nlohmann::json j = report_json(r);
  j.erase("timing");
  return j;
}

TEST(Campaign, ResultsDoNotDependOnJobsOrShards) {
  CampaignOptions one = small_campaign("jobs1", 6, 11);
  one.jobs = 1;
  const Report single = run_campaign(one);
  EXPECT_TRUE(single.complete);
  ASSERT_EQ(single.trials.size(), 6u);

  CampaignOptions two = small_campaign("jobs2", 6, 11);
  two.jobs = 2;
  EXPECT_EQ(without_timing(run_campaign(two)), without_timing(single));

  std::vector<Report> shards;
  for (int k = 1; k <= 3; ++k) {
    CampaignOptions s = small_campaign("shard" + std::to_string(k), 6, 11);
    s.info.shard_index = k;
    s.info.shard_count = 3;
    shards.push_back(run_campaign(s));
    EXPECT_EQ(shards.back().trials.size(), 2u);
  }
  const Report merged = merge_reports(shards);
  EXPECT_TRUE(merged.complete);
  EXPECT_EQ(without_timing(merged), without_timing(single));

  // The report on disk reads back as the same report (that is what --merge reads).
  std::ifstream in(one.out_dir + "/report.json");
  const Report reread = report_from_json(nlohmann::json::parse(in));
  EXPECT_EQ(without_timing(reread), without_timing(single));
  EXPECT_TRUE(fs::exists(one.out_dir + "/report.md"));
}

TEST(Campaign, MergeRefusesForeignOrDuplicateShards) {
  CampaignOptions a = small_campaign("mergeA", 2, 3);
  a.info.shard_count = 2;
  const Report ra = run_campaign(a);
  CampaignOptions b = small_campaign("mergeB", 2, 4);  // another seed
  b.info.shard_index = 2;
  b.info.shard_count = 2;
  const Report rb = run_campaign(b);
  EXPECT_THROW(merge_reports({ra, rb}), std::runtime_error);
  EXPECT_THROW(merge_reports({ra, ra}), std::runtime_error);
  CampaignOptions c = small_campaign("mergeC", 2, 3);  // same seed, another rerun sample
  c.info.shard_index = 2;
  c.info.shard_count = 2;
  c.info.rerun_every = 1;
  EXPECT_THROW(merge_reports({ra, run_campaign(c)}), std::runtime_error);
  EXPECT_FALSE(merge_reports({ra}).complete);  // shard 2 of 2 is missing
}

// With the energy check tightened to zero every gas trial fails; each gets a fail file that
// loads and, run by `cmasim run`'s code path, reproduces the trial's hashes.
TEST(Campaign, FailFilesReproduceTheirTrial) {
  CampaignOptions o = small_campaign("fail", 4, 5);
  o.info.limits.energy_tolerance = 0.0;
  o.info.limits.min_depth = 0.0;
  o.info.limits.depth_fraction = 0.0;
  o.info.limits.max_overlap_time = 0.0;
  const Report r = run_campaign(o);
  int failing = 0;
  for (const TrialResult& t : r.trials) {
    if (t.passed()) continue;
    ++failing;
    const std::string file = o.out_dir + "/" + fail_file_name(t.seed);
    ASSERT_TRUE(fs::exists(file)) << file;
    Diagnostics diag;
    auto spec = load_world_file(file, {}, diag);
    ASSERT_TRUE(spec) << file;
    EXPECT_EQ(spec->seed, t.seed);
    RunOptions run;
    run.hash_without_files = true;
    const RunResult again = run_world(*spec, run);
    EXPECT_EQ(again.trajectory_sha256, t.trajectory_sha256) << file;
    EXPECT_EQ(again.obstacles_sha256, t.obstacles_sha256) << file;
  }
  EXPECT_GT(failing, 0);
  const nlohmann::json j = report_json(r);
  EXPECT_FALSE(j["passed"].get<bool>());
  EXPECT_EQ(j["trials_failed"].get<int>(), failing);
}

TEST(Campaign, InterruptedCampaignWritesAnIncompleteReport) {
  CampaignOptions o = small_campaign("stop", 4, 1);
  std::atomic<bool> stop{true};
  o.stop = &stop;
  const Report r = run_campaign(o);
  EXPECT_FALSE(r.complete);
  std::ifstream in(o.out_dir + "/report.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_FALSE(j["complete"].get<bool>());
  EXPECT_FALSE(j["passed"].get<bool>());
}

}  // namespace
}  // namespace cmasim::stress
