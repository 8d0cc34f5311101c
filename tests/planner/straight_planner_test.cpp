#include <gtest/gtest.h>

#include "cmasim/planner/straight_planner.hpp"

namespace cmasim::planner {
namespace {

TEST(StraightPlanner, FliesAtVmaxFarAwayAndRampsDownNearTheGoal) {
  PlannerConfig config = default_planner_config(PlannerType::Straight);
  config.vmax = 2.0;
  config.braking_distance = 1.0;
  StraightPlanner planner(config);
  std::vector<AgentState> agents(2);
  agents[0].p_W = Vec3(0, 0, 1);
  agents[1].p_W = Vec3(9.5, 0, 1);
  const std::vector<int> members = {0, 1};
  const std::vector<Vec3> goals = {Vec3(10, 0, 1), Vec3(10, 0, 1)};
  Snapshot snap{0.0, agents, {}, {}};
  CommunityTask task{members, goals, 0.25};
  std::vector<PlanOutput> out(2);
  planner.plan(snap, task, 1.0 / 48, out);
  EXPECT_NEAR(out[0].v_setpoint_W.x(), 2.0, 1e-12);
  EXPECT_NEAR(out[0].v_setpoint_W.norm(), 2.0, 1e-12);
  EXPECT_NEAR(out[1].v_setpoint_W.x(), 1.0, 1e-12);  // 0.5 m of 1 m braking distance
  EXPECT_EQ(out[0].status, PlanStatus::Moving);
}

TEST(StraightPlanner, HoldsAtTheGoal) {
  StraightPlanner planner(default_planner_config(PlannerType::Straight));
  std::vector<AgentState> agents(1);
  agents[0].p_W = Vec3(3, 4, 5);
  const std::vector<int> members = {0};
  const std::vector<Vec3> goals = {Vec3(3, 4, 5)};
  std::vector<PlanOutput> out(1);
  planner.plan(Snapshot{0.0, agents, {}, {}}, CommunityTask{members, goals, 0.25}, 0.02, out);
  EXPECT_EQ(out[0].v_setpoint_W, Vec3::Zero());
  EXPECT_EQ(out[0].status, PlanStatus::Arrived);
}

}  // namespace
}  // namespace cmasim::planner
