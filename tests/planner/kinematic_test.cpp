// The kinematic harness, and the failure modes of summed potential fields (scenarios.hpp).
#include <gtest/gtest.h>

#include "cmasim/planner/kinematic.hpp"
#include "cmasim/planner/straight_planner.hpp"
#include "scenarios.hpp"

namespace cmasim::planner {
namespace {

namespace sc = scenarios;

TEST(Kinematic, StraightFlightHasTheClosedFormLengthAndTime) {
  PlannerConfig c = default_planner_config(PlannerType::Straight);
  c.vmax = 2.0;
  c.braking_distance = 1e-6;  // no ramp
  kinematic::Scenario s = sc::base(c, Vec3(20, 10, 3), 1);
  s.dt = 0.01;
  s.tolerance = 0.25;
  s.agents = {sc::agent({1, 5, 1.5}, {11, 5, 1.5}, 0)};
  const kinematic::Result r = kinematic::run(s);
  ASSERT_TRUE(r.all_arrived);
  // Arrival when within 0.25 m: after 9.75 m at 2 m/s = 4.875 s (to one step).
  EXPECT_NEAR(r.agents[0].arrival_time, 4.875, 0.0101);
  EXPECT_NEAR(r.agents[0].path_length, 2.0 * r.agents[0].arrival_time, 1e-9);
  EXPECT_NEAR(kinematic::path_length(r.agents[0].path_W), r.agents[0].path_length, 1e-9);
  EXPECT_EQ(r.contact_ticks, 0);
}

TEST(Kinematic, ObstaclesBounceElasticallyOffTheArena) {
  kinematic::Scenario s =
      sc::base(default_planner_config(PlannerType::Straight), Vec3(10, 10, 3), 1);
  s.dt = 0.1;
  s.duration = 1.0;
  s.obstacles = {sc::sphere({9.0, 5, 1.5}, 0.5, {1, 0, 0})};
  s.agents = {sc::agent({1, 1, 1.5}, {9, 1, 1.5}, 0)};
  s.freeze_on_arrival = false;
  kinematic::Simulator sim(s);
  for (int i = 0; i < 8; ++i) sim.step();
  // Wall at 10 - 0.5 = 9.5: 9.0 + 0.8 = 9.8 reflects to 9.2, moving back.
  EXPECT_NEAR(sim.snapshot().obstacles[0].p_W.x(), 9.2, 1e-9);
  EXPECT_EQ(sim.snapshot().obstacles[0].v_W.x(), -1.0);
}

TEST(Kinematic, ContactsAreCountedAtPhysicalSize) {
  PlannerConfig c = default_planner_config(PlannerType::Straight);
  kinematic::Scenario s = sc::base(c, Vec3(20, 10, 3), 1);
  s.obstacles = {sc::sphere({5, 5, 1.5}, 0.5)};
  // Flies straight through the sphere: contact while the centre is within 0.56 m of its centre.
  s.agents = {sc::agent({2, 5, 1.5}, {8, 5, 1.5}, 0)};
  s.dt = 0.01;
  c.braking_distance = 1e-6;
  s.planners = {c};
  const kinematic::Result r = kinematic::run(s);
  EXPECT_NEAR(r.contact_ticks, 112, 2);        // 1.12 m at 1 m/s in steps of 1 cm
  EXPECT_NEAR(r.min_clearance, -0.06, 1e-12);  // inside the solid it bottoms out at -radius
}

TEST(Kinematic, AnyPlannerCanBePluggedIn) {
  kinematic::Scenario s =
      sc::base(default_planner_config(PlannerType::Straight), Vec3(20, 10, 3), 1);
  s.agents = {sc::agent({2, 5, 1.5}, {8, 5, 1.5}, 0)};
  s.duration = 1.0;
  int built = 0;
  const kinematic::Result r = kinematic::run(s, [&](int community, int members) {
    ++built;
    EXPECT_EQ(community, 0);
    EXPECT_EQ(members, 1);
    return std::make_unique<StraightPlanner>(default_planner_config(PlannerType::Straight));
  });
  EXPECT_EQ(built, 1);
  EXPECT_NEAR(r.agents[0].path_length, 1.0, 1e-9);  // 1 s at 1 m/s
}

// The default world's kind of scene, over several obstacle draws: `cma` brings all five drones
// in without a single contact.
TEST(Kinematic, CmaCrossesTheMovingRoomWithoutContact) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const kinematic::Result r =
        kinematic::run(sc::room(default_planner_config(PlannerType::Cma), seed));
    EXPECT_TRUE(r.all_arrived) << seed;
    EXPECT_EQ(r.contact_ticks, 0) << seed;
    EXPECT_LT(r.makespan, 50.0) << seed;  // the straight diagonal is 25 m at 1 m/s
  }
}

// Twelve drones on a 7 m circle fly to the antipodes, all meeting in the middle: as one
// community and as twelve.
TEST(Kinematic, CmaAntipodalCircleSwapWithoutContact) {
  for (bool separate : {false, true}) {
    const int n = 12;
    kinematic::Scenario s =
        sc::base(default_planner_config(PlannerType::Cma), Vec3(20, 20, 3), separate ? n : 1);
    s.freeze_on_arrival = false;
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * k / n;
      const Vec3 p(10 + 7 * std::cos(a), 10 + 7 * std::sin(a), 1.5);
      s.agents.push_back(sc::agent(p, Vec3(20 - p.x(), 20 - p.y(), 1.5), separate ? k : 0));
    }
    const kinematic::Result r = kinematic::run(s);
    EXPECT_TRUE(r.all_arrived) << separate;
    EXPECT_EQ(r.contact_ticks, 0) << separate;
    EXPECT_LT(r.makespan, 30.0) << separate;  // 14 m straight at 1 m/s
  }
}

struct Mode {
  const char* name;
  kinematic::Scenario (*make)(const PlannerConfig&);
  bool paper_fails;  // the published rule does not arrive, or touches something
};

class FailureMode : public ::testing::TestWithParam<Mode> {};

// Every failure mode: `cma` arrives with zero contacts and never leaves the arena.
TEST_P(FailureMode, CmaArrivesWithoutContact) {
  const kinematic::Result r =
      kinematic::run(GetParam().make(default_planner_config(PlannerType::Cma)));
  EXPECT_TRUE(r.all_arrived);
  EXPECT_EQ(r.contact_ticks, 0);
  EXPECT_GT(r.min_clearance, 0.0);
  for (const auto& a : r.agents) EXPECT_EQ(a.outside_ticks, 0);
}

// The same scenes in 2D mode (planar) behave alike: all bodies are at one height.
TEST_P(FailureMode, PlanarCmaArrivesWithoutContact) {
  PlannerConfig c = default_planner_config(PlannerType::Cma);
  c.planar = true;
  kinematic::Scenario s = GetParam().make(c);
  s.planar = true;
  const kinematic::Result r = kinematic::run(s);
  EXPECT_TRUE(r.all_arrived);
  EXPECT_EQ(r.contact_ticks, 0);
}

// The scenario really is a failure mode of the published rule.
TEST_P(FailureMode, PaperRuleFails) {
  if (!GetParam().paper_fails) GTEST_SKIP() << "the paper's rule copes with this one";
  const kinematic::Result r =
      kinematic::run(GetParam().make(default_planner_config(PlannerType::CmaPaper)));
  EXPECT_TRUE(!r.all_arrived || r.contact_ticks > 0);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, FailureMode,
                         ::testing::Values(Mode{"head_on", sc::head_on, true},
                                           Mode{"u_trap", sc::u_trap, true},
                                           Mode{"gap", sc::gap, true},
                                           Mode{"goal_near_obstacle", sc::goal_near_obstacle, true},
                                           Mode{"cohesion_vs_goal", sc::cohesion_vs_goal, true},
                                           Mode{"fast_crosser", sc::fast_crosser, true},
                                           Mode{"swap_sides", sc::swap_sides, true}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace cmasim::planner
