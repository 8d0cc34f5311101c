// Smooth flight (issue 11): the targets, in full physics with the shipped models, as
// `cmasim run` flies them. Figures are the ones summary.json reports (flight_metrics.hpp):
// quantiles within 2 %, which the thresholds below absorb.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "cmasim/spec/guidance.hpp"
#include "cmasim/spec/world_loader.hpp"
#include "flight_runs.hpp"

namespace cmasim::test {
namespace {

using planner::PlannerType;

// One drone, empty 30 x 12 x 6 m room (the issue's case).
constexpr const char* kEmptyRoom = R"(
name: empty
duration: 60
arena: {size: [30, 12, 6]}
communities:
  - {name: solo, model: crazyflie2, count: 1, start: [2, 2, 2], goal: [27, 9, 4], tolerance: 0.25}
planner: {type: cma, rate: 48, vmax: 1.0}
record: {rate: 60}
)";

TEST(Flight, OneDroneInAnEmptyRoomFliesLikeTheStraightPlanner) {
  const FlightRun cma = run_flight(kEmptyRoom);
  const FlightRun straight = run_flight(kEmptyRoom, straight_options());
  ASSERT_TRUE(cma.all_reached) << cma.describe();
  ASSERT_TRUE(straight.all_reached) << straight.describe();
  const FlightQuality& f = cma.result.drones[0].flight;
  // Take-off and arrival are a few percent of the samples: the median is the cruise's.
  EXPECT_LE(f.accel_median, 0.1) << cma.describe();
  EXPECT_LE(cma.time_to_goal, 1.05 * straight.time_to_goal)
      << cma.time_to_goal << " vs " << straight.time_to_goal;
  EXPECT_LE(f.sharp_turn_fraction, 0.005);
  EXPECT_GT(f.speed_efficiency, 0.9);
}

TEST(Flight, DefaultWorldIsSmoothFastAndClean) {
  const FlightRun cma = run_flight("worlds/default.yaml");
  const FlightRun straight = run_flight("worlds/default.yaml", straight_options());
  ASSERT_TRUE(cma.all_reached) << cma.describe();
  ASSERT_TRUE(straight.all_reached) << straight.describe();
  const CommunityResult& c = cma.result.communities[0];
  EXPECT_LE(c.flight.accel_median, 0.3) << cma.describe();
  EXPECT_LE(c.flight.sharp_turn_fraction, 0.005) << cma.describe();
  EXPECT_LE(cma.time_to_goal, 1.2 * straight.time_to_goal)
      << cma.time_to_goal << " vs " << straight.time_to_goal;
  EXPECT_EQ(cma.drone_obstacle, 0);
  EXPECT_EQ(cma.drone_drone, 0);
  EXPECT_EQ(cma.drone_arena, 0);
}

// Touching a wall is a crash: every drone of tests/data/flight/wall_crash.yaml reaches its goal
// with no obstacle or drone contact, but one of them flies into the wall, so the run is not clean.
TEST(Flight, ADroneThatHitsAWallIsNotClean) {
  const FlightRun r = run_flight("tests/data/flight/wall_crash.yaml");
  EXPECT_TRUE(r.all_reached) << r.describe();
  EXPECT_EQ(r.drone_obstacle + r.drone_drone, 0) << r.describe();
  EXPECT_GT(r.drone_arena, 0) << r.describe();
  EXPECT_FALSE(r.clean()) << r.describe();
}

TEST(Flight, DynamicFieldShippedSeedsStayCleanAndSmooth) {
  int clean = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const FlightRun r = run_flight("worlds/dynamic_field.yaml", seed_options(seed));
    clean += r.clean();
    EXPECT_TRUE(r.clean()) << "seed " << seed << ": " << r.describe();
    EXPECT_LE(r.result.communities[0].flight.accel_median, 0.5)
        << "seed " << seed << ": " << r.describe();
  }
  EXPECT_EQ(clean, 20);
}

std::vector<std::string> scenario_worlds() {
  std::vector<std::string> files;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(CMASIM_SOURCE_DIR) + "/worlds/scenarios"))
    if (e.path().extension() == ".yaml")
      files.push_back("worlds/scenarios/" + e.path().filename().string());
  std::sort(files.begin(), files.end());
  return files;
}

class ScenarioWorld : public ::testing::TestWithParam<std::string> {};

TEST_P(ScenarioWorld, SucceedsWithoutContacts) {
  const FlightRun r = run_flight(GetParam());
  EXPECT_TRUE(r.all_reached) << r.describe();
  EXPECT_EQ(r.drone_obstacle, 0) << r.describe();
  EXPECT_EQ(r.drone_drone, 0) << r.describe();
  EXPECT_EQ(r.drone_arena, 0) << r.describe();
}

INSTANTIATE_TEST_SUITE_P(Worlds, ScenarioWorld, ::testing::ValuesIn(scenario_worlds()),
                         [](const auto& info) {
                           return std::filesystem::path(info.param).stem().string();
                         });

// The longest member's geodesic through the static geometry, start to goal [m]: the community
// field's distance plus the member's formation offset (an upper bound of its own geodesic).
double longest_geodesic(const std::string& world) {
  Diagnostics diag;
  const auto spec = load_world_file(std::string(CMASIM_SOURCE_DIR) + "/" + world, {}, diag);
  EXPECT_TRUE(spec && spec->guidance);
  if (!spec || !spec->guidance) return 0.0;
  double longest = 0.0;
  for (std::size_t i = 0; i < spec->drones.size(); ++i) {
    const planner::NavigationField* f = spec->guidance->drone_field[i];
    EXPECT_NE(f, nullptr);
    if (f == nullptr) continue;
    const DroneSpec& d = spec->drones[i];
    longest = std::max(longest, f->distance_at(d.start_W) + (d.goal_W - f->goal_W()).norm());
  }
  return longest;
}

// Structured spaces (issue 24): `cma` arrives along the geodesic with no contact of any kind,
// within 1.3 x the geodesic time at vmax plus 3 s (take-off, the 0.25 s the 4 m/s^2 setpoint slew
// needs to reach vmax, and the arrival ramp over braking_distance, which adds ~0.4 s); cma-paper
// does not arrive clean. Measured: serpentine 53.3 s (longest geodesic 52.9 m), room_door
// 15.5 s (15.4 m), warehouse 34.1 s (33.3 m).
TEST(Flight, StructuredScenariosArriveAlongTheGeodesicWhereThePaperRuleFails) {
  for (const char* world : {"worlds/scenarios/serpentine.yaml", "worlds/scenarios/room_door.yaml",
                            "worlds/warehouse.yaml"}) {
    const FlightRun cma = run_flight(world);
    EXPECT_TRUE(cma.clean()) << world << ": " << cma.describe();
    double last = 0.0;
    for (const CommunityResult& c : cma.result.communities) last = std::max(last, c.time_to_goal);
    const double geodesic = longest_geodesic(world);
    EXPECT_GT(geodesic, 0.0) << world;
    EXPECT_LE(last, 1.3 * geodesic / 1.0 + 3.0) << world << ": geodesic " << geodesic << " m";
    FlightRunOptions paper;
    paper.planner = PlannerType::CmaPaper;
    const FlightRun p = run_flight(world, paper);
    EXPECT_FALSE(p.clean()) << world << ": " << p.describe();
  }
}

TEST(Flight, Flock30KeepsItsOrder) {
  const FlightRun r = run_flight("worlds/flock30.yaml");
  ASSERT_EQ(r.result.communities.size(), 1u);
  const CommunityResult& c = r.result.communities[0];
  EXPECT_TRUE(r.all_reached) << r.describe();
  EXPECT_GE(c.phi_corr, 0.95) << r.describe();
  EXPECT_GE(c.phi_vel, 0.85) << r.describe();
  EXPECT_EQ(r.drone_drone, 0) << r.describe();
  EXPECT_EQ(r.drone_obstacle, 0) << r.describe();
  EXPECT_EQ(r.drone_arena, 0) << r.describe();
  // min_separation is centre to centre (summary.json's). Measured: 0.362 m, i.e. a surface gap of
  // 0.239 m between the 0.0613 m bounding spheres (docs/planner.md).
  const double allowance = 0.5;
  // NaN: no two drones ever came within the proximity range (0.5 m), which passes too.
  EXPECT_FALSE(c.min_separation < 0.5 * allowance) << r.describe();
}

}  // namespace
}  // namespace cmasim::test
