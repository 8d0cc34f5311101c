// The figures sweep.csv and sweep.md derive from a run's summary.json (sweep/src/tables.cpp):
// a drone that touched the arena (a wall, the floor, the ceiling) has crashed, so its run is not
// clean and its contacts count with the other drone contacts.
#include <gtest/gtest.h>

#include "records.hpp"

namespace cmasim::sweep {
namespace {

// A summary where every community succeeded, with these drone contacts.
Json summary(int drone_obstacle, int drone_drone, int drone_arena) {
  return {
      {"collisions",
       {{"drone_obstacle", drone_obstacle},
        {"drone_drone", drone_drone},
        {"drone_arena", drone_arena},
        {"obstacle_obstacle", 7},
        {"obstacle_arena", 5}}},
      {"communities", Json::array({{{"name", "a"}, {"success", true}, {"time_to_goal", 3.0}}})}};
}

TEST(SweepTables, ADroneArenaContactIsNotClean) {
  const Json d = derived_metrics(summary(0, 0, 2));
  EXPECT_EQ(d["success"], 1);
  EXPECT_EQ(d["clean"], 0);
  EXPECT_EQ(d["drone_arena_contacts"], 2);
  EXPECT_EQ(d["contacts"], 2);  // obstacles' own contacts are not the drones'
  EXPECT_EQ(derived_metrics(summary(0, 0, 0))["clean"], 1);
  EXPECT_EQ(derived_metrics(summary(1, 3, 2))["contacts"], 6);
}

TEST(SweepTables, NoArenaCountMeansNoCleanVerdict) {
  Json s = summary(0, 0, 0);
  s["collisions"].erase("drone_arena");
  const Json d = derived_metrics(s);
  EXPECT_TRUE(d["clean"].is_null());
  EXPECT_TRUE(d["contacts"].is_null());
}

Json record(int index, const Json& s) {
  return {{"index", index},    {"hash", "c0"},
          {"status", "ok"},    {"world", "w.yaml"},
          {"seed", index + 1}, {"values", Json::array({"straight"})},
          {"summary", s},      {"derived", derived_metrics(s)}};
}

TEST(SweepTables, OverviewHasADroneArenaColumn) {
  TableInfo info;
  info.spec = "s.yaml";
  info.parameters = {"planner.type"};
  info.metrics = {"success"};
  info.runs_total = 2;
  const std::vector<Json> records = {record(0, summary(0, 0, 2)), record(1, summary(1, 0, 3))};
  const std::string md = sweep_markdown(info, records, true);
  EXPECT_NE(md.find("| planner.type | runs | clean successes | all reached | drone–obstacle "
                    "contacts | drone–drone contacts | drone–arena contacts | mean success |\n"
                    "|---|---|---|---|---|---|---|---|\n"
                    "| `straight` | 2 | 0/2 | 2/2 | 1 | 0 | 5 | 1 |\n"),
            std::string::npos)
      << md;
  const std::string csv = sweep_csv(info, records);
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_NE(header.find(",drone_arena_contacts,"), std::string::npos) << header;
}

// A mean never drops runs silently (issue 25: the README's mean min_clearance covered 17 of 20
// runs): a run without the figure makes the overview say over how many runs the mean is.
TEST(SweepTables, AMeanOverFewerRunsThanFinishedSaysSo) {
  TableInfo info;
  info.spec = "s.yaml";
  info.parameters = {"planner.type"};
  info.metrics = {"min_clearance", "success"};
  info.runs_total = 3;
  Json with = summary(0, 0, 0), without = summary(0, 0, 0);
  with["communities"][0]["min_clearance"] = 0.25;
  without["communities"][0]["min_clearance"] = nullptr;
  const std::vector<Json> records = {record(0, with), record(1, with), record(2, without)};
  const std::string md = sweep_markdown(info, records, true);
  EXPECT_NE(md.find("| `straight` | 3 | 3/3 | 3/3 | 0 | 0 | 0 | 0.25 (n = 2 of 3) | 1 |\n"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("mean min_clearance [m]"), std::string::npos) << md;
}

}  // namespace
}  // namespace cmasim::sweep
