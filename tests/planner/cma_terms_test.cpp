// Each term of the CMA rule against hand-derived expectations (tolerance 1e-12 unless stated).
#include <gtest/gtest.h>

#include "test_util.hpp"

namespace cmasim::planner {
namespace {

using testing::agent_at;
using testing::bare_paper;
using testing::sphere_at;
using testing::Tick;

constexpr double kTol = 1e-12;

void expect_vec(const Vec3& a, const Vec3& b, double tol = kTol) {
  EXPECT_NEAR((a - b).norm(), 0.0, tol) << "got " << a.transpose() << " want " << b.transpose();
}

TEST(CmaTerms, SeparationSumsAwayFromNeighboursInsideTheAllowanceOfAnyCommunity) {
  Tick k;
  k.agents = {agent_at({0, 0, 0}), agent_at({0.3, 0, 0}), agent_at({0, 0.2, 0}, Vec3::Zero(), 1),
              agent_at({2, 0, 0})};
  k.members = {0, 1, 3};
  k.goals = {Vec3(0, 0, 10), Vec3(0, 0, 10), Vec3(0, 0, 10)};
  CmaPlanner p(bare_paper(), 3);  // allowance 0.5
  k.run(p);
  // -(0.3,0,0) - (0,0.2,0): agent 2 is of another community and still counts; agent 3 is far.
  expect_vec(p.terms(0, k.agents[0].p_W, Vec3::Zero()).separation,
             Vec3(-0.3, -0.2, 0).normalized());
}

TEST(CmaTerms, AlignmentIsMeanVelocityOfTheOthersMinusOwn) {
  Tick k;
  k.agents = {agent_at({0, 0, 0}, {1, 0, 0}), agent_at({10, 0, 0}, {0, 1, 0}),
              agent_at({0, 10, 0}, {0, 0, 2})};
  k.members = {0, 1, 2};
  k.goals.assign(3, Vec3(50, 50, 50));
  CmaPlanner p(bare_paper(), 3);
  k.run(p);
  // (0, 0.5, 1) - (1, 0, 0) = (-1, 0.5, 1), norm 1.5.
  expect_vec(p.terms(0, k.agents[0].p_W, k.agents[0].v_W).alignment, Vec3(-2, 1, 2) / 3.0);
}

TEST(CmaTerms, CohesionPointsAtTheMeanPositionOfTheOthers) {
  Tick k;
  k.agents = {agent_at({0, 0, 0}), agent_at({4, 0, 0}), agent_at({0, 6, 0})};
  k.members = {0, 1, 2};
  k.goals.assign(3, Vec3(50, 50, 50));
  CmaPlanner p(bare_paper(), 3);
  k.run(p);
  expect_vec(p.terms(0, k.agents[0].p_W, Vec3::Zero()).cohesion, Vec3(2, 3, 0) / std::sqrt(13.0));
}

TEST(CmaTerms, SeekingPointsAtTheGoal) {
  Tick k;
  k.agents = {agent_at({1, 2, 3})};
  k.members = {0};
  k.goals = {Vec3(4, 6, 3)};
  CmaPlanner p(bare_paper(), 1);
  k.run(p);
  expect_vec(p.terms(0, k.agents[0].p_W, Vec3::Zero()).goal, Vec3(0.6, 0.8, 0));
}

TEST(CmaTerms, ObstacleAvoidancePointsAwayFromCentresOfRegionsThatContainTheVehicle) {
  Tick k;
  k.agents = {agent_at({0.2, 0.1, 0})};
  k.members = {0};
  k.goals = {Vec3(10, 0, 0)};
  // Region = radius 0.5 x field_weight 2 = 1: the first contains the vehicle (0.806 away), the
  // second (1.2 away) does not.
  k.obstacles = {sphere_at({1, 0, 0}, 0.5), sphere_at({0.2, -1.1, 0}, 0.5)};
  CmaPlanner p(bare_paper(), 1);
  k.run(p);
  expect_vec(p.terms(0, k.agents[0].p_W, Vec3::Zero()).obstacle, Vec3(-0.8, 0.1, 0).normalized());
  k.obstacles[1].p_W = Vec3(0.2, -0.9, 0);  // now 0.9 away: both count
  k.run(p);
  expect_vec(p.terms(0, k.agents[0].p_W, Vec3::Zero()).obstacle,
             (Vec3(-0.8, 0.1, 0) + Vec3(0, 1.0, 0)).normalized());
}

TEST(CmaTerms, ZeroTermsStayZeroAndTheOutputIsFinite) {
  Tick k;
  k.agents = {agent_at({3, 3, 3})};
  k.members = {0};
  k.goals = {Vec3(3, 3, 3)};  // at the goal, alone, no obstacles: every term is zero
  CmaPlanner p(bare_paper(), 1);
  const auto out = k.run(p);
  const auto t = p.terms(0, k.agents[0].p_W, Vec3::Zero());
  for (const Vec3& v : {t.separation, t.alignment, t.cohesion, t.goal, t.obstacle})
    EXPECT_EQ(v, Vec3::Zero());
  EXPECT_EQ(out[0].v_setpoint_W, Vec3::Zero());
}

TEST(CmaRule, WeightedSumIsScaledToVmax) {
  Tick k;
  k.agents = {agent_at({0, 0, 0}), agent_at({0, 4, 0})};
  k.members = {0, 1};
  k.goals = {Vec3(10, 0, 0), Vec3(10, 4, 0)};
  PlannerConfig c = bare_paper();
  c.vmax = 2.5;
  c.weights = {0.0, 0.0, 2.0, 1.0, 0.0};  // cohesion twice the goal
  CmaPlanner p(c, 2);
  const auto out = k.run(p);
  // 2 * (0,1,0) + 1 * (1,0,0), scaled to 2.5 m/s.
  expect_vec(out[0].v_setpoint_W, 2.5 * Vec3(1, 2, 0).normalized());
  expect_vec(out[1].v_setpoint_W, 2.5 * Vec3(1, -2, 0).normalized());
}

TEST(CmaRule, InterpolationFollowsTheFormula) {
  Tick k;
  k.agents = {agent_at({0, 0, 0})};
  k.members = {0};
  k.goals = {Vec3(10, 0, 0)};
  PlannerConfig c = bare_paper();
  c.interpolation = 0.3;
  CmaPlanner p(c, 1);
  // v*_1 = 0.7 * vmax x + 0.3 * 0; v*_2 = 0.7 * vmax x + 0.3 * v*_1 (same snapshot).
  const Vec3 v1 = k.run(p)[0].v_setpoint_W;
  expect_vec(v1, Vec3(0.7, 0, 0));
  const Vec3 v2 = k.run(p)[0].v_setpoint_W;
  expect_vec(v2, Vec3(0.7 + 0.3 * 0.7, 0, 0));
}

TEST(CmaFields, PaperModeAmplifiesByMotionRelativeToTheSlowestObstacle) {
  Tick k;
  k.agents = {agent_at({0, 0, 0})};
  k.members = {0};
  k.goals = {Vec3(0, 10, 0)};
  // Two equal spheres 1.5 m away on either side; plain region radius 1. The right one moves
  // 1 m/s faster than the slowest (0.2 m/s): a = 1 + 1 * 1/1 = 2, radius 2 > 1.5.
  k.obstacles = {sphere_at({-1.5, 0, 0}, 0.5, {0, 0.2, 0}),
                 sphere_at({1.5, 0, 0}, 0.5, {0, 1.2, 0})};
  PlannerConfig c = bare_paper();
  c.motion_gain = 1.0;
  CmaPlanner p(c, 1);
  k.run(p);
  expect_vec(p.terms(0, k.agents[0].p_W, Vec3::Zero()).obstacle, Vec3(-1, 0, 0));
  c.motion_gain = 0.4;  // a = 1.4: radius 1.4 < 1.5, no field reaches the vehicle
  CmaPlanner q(c, 1);
  k.run(q);
  EXPECT_EQ(q.terms(0, k.agents[0].p_W, Vec3::Zero()).obstacle, Vec3::Zero());
}

TEST(CmaFields, ClosingModeAmplifiesOnlyWhatApproachesTheVehicle) {
  Tick k;
  k.agents = {agent_at({0, 0, 0})};
  k.members = {0};
  k.goals = {Vec3(0, 10, 0)};
  PlannerConfig c = bare_paper();
  c.motion_mode = MotionMode::Closing;
  c.motion_gain = 1.0;
  // Approaching at 1 m/s along the line of sight: a = 2, radius 2 > 1.5.
  k.obstacles = {sphere_at({1.5, 0, 0}, 0.5, {-1, 0, 0})};
  CmaPlanner p(c, 1);
  k.run(p);
  expect_vec(p.terms(0, k.agents[0].p_W, Vec3::Zero()).obstacle, Vec3(-1, 0, 0));
  k.obstacles[0].v_W = Vec3(1, 0, 0);  // receding: a = 1
  k.run(p);
  EXPECT_EQ(p.terms(0, k.agents[0].p_W, Vec3::Zero()).obstacle, Vec3::Zero());
  k.obstacles[0].v_W = Vec3(0, 1, 0);  // crossing: no closing speed
  k.run(p);
  EXPECT_EQ(p.terms(0, k.agents[0].p_W, Vec3::Zero()).obstacle, Vec3::Zero());
}

TEST(CmaFields, RealBodiesGrowRegionsByTheVehicleRadius) {
  Tick k;
  k.agents = {agent_at({1.05, 0, 0}, Vec3::Zero(), 0, 0.1)};
  k.members = {0};
  k.goals = {Vec3(10, 0, 0)};
  k.obstacles = {sphere_at({0, 0, 0}, 0.5)};  // region radius 1; the body reaches to 0.95
  CmaPlanner paper(bare_paper(), 1);
  k.run(paper);
  EXPECT_EQ(paper.terms(0, k.agents[0].p_W, Vec3::Zero()).obstacle, Vec3::Zero());
  PlannerConfig c = bare_paper();
  c.real_bodies = true;
  CmaPlanner real(c, 1);
  k.run(real);
  expect_vec(real.terms(0, k.agents[0].p_W, Vec3::Zero()).obstacle, Vec3(1, 0, 0));
}

TEST(CmaFields, GoalClearanceShrinksARegionThatCoversTheGoal) {
  Tick k;
  k.agents = {agent_at({1.8, 0.5, 0})};
  k.members = {0};
  k.goals = {Vec3(1.85, 0, 0)};  // gauge 1.85 / 1 inside the region of scale 2
  k.obstacles = {sphere_at({0, 0, 0}, 1.0)};
  CmaPlanner paper(bare_paper(), 1);
  k.run(paper);
  EXPECT_NE(paper.terms(0, k.agents[0].p_W, Vec3::Zero()).obstacle, Vec3::Zero());
  PlannerConfig c = bare_paper();
  c.goal_clearance = true;  // scale 0.9 * 1.85 = 1.665 < |(1.8, 0.5)| = 1.868
  CmaPlanner clear(c, 1);
  k.run(clear);
  EXPECT_EQ(clear.terms(0, k.agents[0].p_W, Vec3::Zero()).obstacle, Vec3::Zero());
}

TEST(CmaRule, TieBreakTurnsBothHeadOnVehiclesToTheirRight) {
  Tick k;
  k.agents = {agent_at({0, 0, 0}, Vec3::Zero(), 0), agent_at({0.4, 0, 0}, Vec3::Zero(), 1)};
  k.members = {0};
  k.goals = {Vec3(10, 0, 0)};
  PlannerConfig c = bare_paper();
  c.tie_break = true;
  CmaPlanner p(c, 1);
  k.run(p);
  // d = (-0.4, 0, 0), c = 1, plus 0.5 * 0.4 to the right of +x, which is -y.
  expect_vec(p.terms(0, k.agents[0].p_W, Vec3::Zero()).separation, Vec3(-1, -0.5, 0).normalized());
  Tick k2 = k;
  k2.members = {1};
  k2.goals = {Vec3(-10, 0, 0)};
  CmaPlanner q(c, 1);
  k2.run(q);
  expect_vec(q.terms(0, k2.agents[1].p_W, Vec3::Zero()).separation, Vec3(1, 0.5, 0).normalized());
}

TEST(CmaRule, GoalPriorityRemovesTheFlockingComponentAgainstTheGoal) {
  Tick k;
  k.agents = {agent_at({0, 0, 0}), agent_at({-3, 1, 0})};
  k.members = {0, 1};
  k.goals = {Vec3(10, 0, 0), Vec3(-10, 1, 0)};
  PlannerConfig c = bare_paper();
  c.weights = {0.0, 0.0, 1.0, 1.0, 0.0};
  c.goal_priority = true;
  CmaPlanner p(c, 2);
  const auto out = k.run(p);
  // cohesion (-3,1)/sqrt(10) loses its -x part: s = (0, 1/sqrt(10)) + (1, 0).
  expect_vec(out[0].v_setpoint_W, Vec3(1, 1 / std::sqrt(10.0), 0).normalized());
}

TEST(CmaRule, ArrivalRampsTheSpeedDownInsideTheBrakingDistance) {
  Tick k;
  k.agents = {agent_at({0, 0, 0})};
  k.members = {0};
  k.goals = {Vec3(0.4, 0, 0)};
  PlannerConfig c = bare_paper();
  c.arrival = true;
  c.braking_distance = 1.0;
  CmaPlanner p(c, 1);
  expect_vec(k.run(p)[0].v_setpoint_W, Vec3(0.4, 0, 0));
}

TEST(CmaRule, PlanarModeIgnoresZ) {
  Tick k;
  k.agents = {agent_at({0, 0, 0})};
  k.members = {0};
  k.goals = {Vec3(3, 4, 7)};
  k.obstacles = {sphere_at({0.8, 0, 5}, 0.5)};  // 0.8 away in xy: inside the region when planar
  PlannerConfig c = bare_paper();
  c.planar = true;
  CmaPlanner p(c, 1);
  const auto out = k.run(p);
  expect_vec(p.terms(0, k.agents[0].p_W, Vec3::Zero()).goal, Vec3(0.6, 0.8, 0));
  expect_vec(p.terms(0, k.agents[0].p_W, Vec3::Zero()).obstacle, Vec3(-1, 0, 0));
  EXPECT_EQ(out[0].v_setpoint_W.z(), 0.0);
  CmaPlanner q(bare_paper(), 1);  // 3D: the sphere is 5 m above, nowhere near
  k.run(q);
  EXPECT_EQ(q.terms(0, k.agents[0].p_W, Vec3::Zero()).obstacle, Vec3::Zero());
}

}  // namespace
}  // namespace cmasim::planner
