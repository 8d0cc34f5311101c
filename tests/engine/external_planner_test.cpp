// planner: {type: external}: the engine's setpoint hook, its checks and its failures.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "cmasim/engine/simulation.hpp"
#include "cmasim/recording/run.hpp"
#include "test_worlds.hpp"

namespace cmasim {
namespace {

const char* kWorld = R"(
duration: 2
arena: {size: [8, 6, 4]}
communities:
  - {name: ext, model: crazyflie2, count: 2, start: [1, 1, 1], goal: [6, 4, 2], planner: {type: external, rate: 48, vmax: 1.5}}
  - {name: builtin, model: crazyflie2, count: 1, start: [1, 4, 1], goal: [6, 1, 2]}
)";

struct Constant : ExternalPlanner {
  Vec3 v = Vec3(1.0, 0.0, 0.0);
  bool fail = false;
  void plan(int, const planner::Snapshot&, const planner::CommunityTask&, double,
            std::span<Vec3> out) override {
    if (fail) throw std::runtime_error("source failed");
    for (Vec3& x : out) x = v;
  }
};

TEST(ExternalPlanner, SetpointsAreCheckedAndCommittedAtThePlannerTick) {
  auto spec = test::load_test_world(kWorld);
  ASSERT_TRUE(spec);
  Simulation sim(*spec);
  EXPECT_EQ(sim.next_plan_tick(0), 0);
  const std::vector<Vec3> v{Vec3(0.5, 0, 0), Vec3(0, 0.5, 0)};
  sim.set_external_setpoints(0, v);
  EXPECT_EQ(sim.state().drones[0].v_setpoint_W, Vec3::Zero());  // not before the planner tick
  sim.step();
  EXPECT_EQ(sim.state().drones[0].v_setpoint_W, v[0]);
  EXPECT_EQ(sim.state().drones[1].v_setpoint_W, v[1]);
  EXPECT_EQ(sim.next_plan_tick(0), 5);  // 240 Hz / 48 Hz

  const std::vector<Vec3> nan{Vec3(NAN, 0, 0), Vec3::Zero()};
  EXPECT_THROW(sim.set_external_setpoints(0, nan), std::invalid_argument);
  const std::vector<Vec3> fast{Vec3::Zero(), Vec3(1.5, 0.1, 0)};
  try {
    sim.set_external_setpoints(0, fast);
    ADD_FAILURE() << "a setpoint faster than vmax was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("member 1 (drone 1)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("vmax 1.5 m/s"), std::string::npos) << e.what();
  }
  // Exactly vmax, up to rounding, is fine.
  const std::vector<Vec3> at_vmax{Vec3(1.5, 0, 0), Vec3(0, 0, 1.5 * (1 + 1e-12))};
  EXPECT_NO_THROW(sim.set_external_setpoints(0, at_vmax));
  EXPECT_THROW(sim.set_external_setpoints(0, std::vector<Vec3>(3)), std::invalid_argument);
  EXPECT_THROW(sim.set_external_setpoints(1, std::vector<Vec3>(1)), std::invalid_argument);
  EXPECT_THROW(sim.set_external_setpoints(2, std::vector<Vec3>(1)), std::invalid_argument);
}

TEST(ExternalPlanner, ASourceThatThrowsStopsTheStepBeforeAnythingMoves) {
  auto spec = test::load_test_world(kWorld);
  ASSERT_TRUE(spec);
  Simulation sim(*spec);
  Constant source;
  sim.set_external_planner(&source);
  for (int i = 0; i < 5; ++i) sim.step();
  const SimState before = sim.state();
  source.fail = true;
  EXPECT_THROW(sim.step(), std::runtime_error);
  EXPECT_EQ(sim.state().tick, before.tick);
  EXPECT_EQ(sim.state().drones[0].p_WB, before.drones[0].p_WB);
  source.fail = false;
  source.v = Vec3(NAN, 0, 0);
  EXPECT_THROW(sim.step(), std::invalid_argument);  // checked like set_external_setpoints
  EXPECT_EQ(sim.state().tick, before.tick);
  source.v = Vec3(1, 0, 0);
  sim.step();
  EXPECT_EQ(sim.state().drones[1].v_setpoint_W, Vec3(1, 0, 0));
}

TEST(ExternalPlanner, RunWorldNeedsASourceAndEndsCleanlyWhenItThrows) {
  auto spec = test::load_test_world(kWorld);
  ASSERT_TRUE(spec);
  const auto dir = std::filesystem::path(::testing::TempDir()) / "cmasim_external";
  std::filesystem::remove_all(dir);
  RunOptions options;
  options.out_dir = dir.string();
  EXPECT_THROW(run_world(*spec, options), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.json"));  // refused before anything ran

  struct FailLater : Constant {
    void plan(int c, const planner::Snapshot& s, const planner::CommunityTask& t, double dt,
              std::span<Vec3> out) override {
      if (s.t > 1.0) throw std::runtime_error("late failure");
      Constant::plan(c, s, t, dt, out);
    }
  } source;
  options.external_planner = &source;
  EXPECT_THROW(run_world(*spec, options), std::runtime_error);
  ASSERT_TRUE(std::filesystem::exists(dir / "summary.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "trajectory.csv.partial"));
  std::ifstream in(dir / "summary.json");
  const std::string summary((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(summary.find("\"complete\": false"), std::string::npos);
  EXPECT_NE(summary.find("late failure"), std::string::npos);
  EXPECT_NE(summary.find("\"planner\": \"external\""), std::string::npos);
}

}  // namespace
}  // namespace cmasim
