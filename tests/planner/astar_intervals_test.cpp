// The astar-intervals baseline: shortest grid paths, frozen obstacles, replanning, statuses.
#include <gtest/gtest.h>

#include "cmasim/planner/astar_intervals_planner.hpp"
#include "cmasim/planner/kinematic.hpp"
#include "cmasim/planner/obstacle_geometry.hpp"
#include "scenarios.hpp"

namespace cmasim::planner {
namespace {

namespace sc = scenarios;

PlannerConfig astar(double cell, bool planar) {
  PlannerConfig c = default_planner_config(PlannerType::AStarIntervals);
  c.cell = cell;
  c.planar = planar;
  return c;
}

TEST(AStarIntervals, OpenArenaPathIsTheGridDiagonalAndSpeedIsVmax) {
  AStarIntervalsPlanner p(astar(0.5, true), 1);
  std::vector<AgentState> agents(1);
  agents[0].p_W = Vec3(0.25, 0.25, 1);
  const std::vector<int> members = {0};
  const std::vector<Vec3> goals = {Vec3(5.25, 5.25, 1)};
  std::vector<PlanOutput> out(1);
  p.plan(Snapshot{0.0, agents, {}, ArenaBounds{Vec3::Zero(), Vec3(10, 10, 2)}},
         CommunityTask{members, goals, 0.25}, 0.02, out);
  // Ten diagonal cells: the path is the straight diagonal, length 5 sqrt 2.
  EXPECT_NEAR(kinematic::path_length(p.path(0)), 5.0 * std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(out[0].v_setpoint_W.norm(), 1.0, 1e-12);
  EXPECT_NEAR(out[0].v_setpoint_W.normalized().dot(Vec3(1, 1, 0).normalized()), 1.0, 1e-12);
  EXPECT_EQ(out[0].status, PlanStatus::Moving);
}

TEST(AStarIntervals, RoutesAroundAWallThroughItsGap) {
  // A wall across x = 5 with a gap at y in [8, 9]: the path must pass through the gap.
  AStarIntervalsPlanner p(astar(0.25, true), 1);
  std::vector<AgentState> agents(1);
  agents[0].p_W = Vec3(1, 1, 1);
  agents[0].radius = 0.06;
  std::vector<ObstacleState> obstacles = {sc::box({5, 4, 1}, {0.5, 8, 2}),
                                          sc::box({5, 9.5, 1}, {0.5, 1, 2})};
  const std::vector<int> members = {0};
  const std::vector<Vec3> goals = {Vec3(9, 1, 1)};
  std::vector<PlanOutput> out(1);
  p.plan(Snapshot{0.0, agents, obstacles, ArenaBounds{Vec3::Zero(), Vec3(10, 10, 2)}},
         CommunityTask{members, goals, 0.25}, 0.02, out);
  bool through_gap = false;
  for (const Vec3& q : p.path(0)) {
    EXPECT_GT(distance_to_shape(obstacles[0], q, 1.0, true), 0.06 - 1e-12);
    EXPECT_GT(distance_to_shape(obstacles[1], q, 1.0, true), 0.06 - 1e-12);
    through_gap = through_gap || (std::abs(q.x() - 5) < 0.3 && q.y() > 8 && q.y() < 9);
  }
  EXPECT_TRUE(through_gap);
  // At least the two straight legs via the gap's centre line.
  EXPECT_GT(kinematic::path_length(p.path(0)), 2 * std::hypot(4.0, 7.0) - 0.5);
}

TEST(AStarIntervals, NoPathHoldsWithStatusStalled) {
  AStarIntervalsPlanner p(astar(0.25, true), 1);
  std::vector<AgentState> agents(1);
  agents[0].p_W = Vec3(1, 1, 1);
  std::vector<ObstacleState> obstacles = {sc::box({5, 5, 1}, {0.5, 10, 2})};  // wall, no gap
  const std::vector<int> members = {0};
  const std::vector<Vec3> goals = {Vec3(9, 1, 1)};
  std::vector<PlanOutput> out(1);
  p.plan(Snapshot{0.0, agents, obstacles, ArenaBounds{Vec3::Zero(), Vec3(10, 10, 2)}},
         CommunityTask{members, goals, 0.25}, 0.02, out);
  EXPECT_EQ(out[0].status, PlanStatus::Stalled);
  EXPECT_EQ(out[0].v_setpoint_W, Vec3::Zero());
}

TEST(AStarIntervals, KinematicRunsThroughTheUTrapIn3DAndPlanar) {
  for (bool planar : {false, true}) {
    kinematic::Scenario s = sc::u_trap(astar(0.25, planar));
    s.planar = planar;
    const kinematic::Result r = kinematic::run(s);
    EXPECT_TRUE(r.all_arrived) << planar;
    EXPECT_EQ(r.contact_ticks, 0) << planar;
    // Around the trap: longer than the 14 m straight line, shorter than going round twice.
    EXPECT_GT(r.agents[0].path_length, 14.5);
    EXPECT_LT(r.agents[0].path_length, 22.0);
  }
}

TEST(AStarIntervals, ReplansAroundAMovingObstacleEveryInterval) {
  PlannerConfig c = astar(0.25, true);
  c.replan = 0.25;
  kinematic::Scenario s = sc::fast_crosser(c);
  s.planar = true;
  const kinematic::Result r = kinematic::run(s);
  EXPECT_TRUE(r.all_arrived);
  EXPECT_GT(r.agents[0].arrival_time, 16.0 * 0.75 / c.vmax);
}

}  // namespace
}  // namespace cmasim::planner
