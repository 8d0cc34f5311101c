// Bezier smoothing, order independence, determinism and statuses of the CMA planner.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "cmasim/planner/bezier.hpp"
#include "cmasim/planner/kinematic.hpp"
#include "scenarios.hpp"
#include "test_util.hpp"

namespace cmasim::planner {
namespace {

using testing::agent_at;
using testing::bare_paper;
using testing::sphere_at;
using testing::Tick;

TEST(Bezier, CubicMatchesTheBernsteinFormula) {
  const std::vector<Vec3> P = {Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(3, 3, 1), Vec3(4, 0, 2)};
  for (double t : {0.0, 0.1, 1.0 / 3, 0.5, 2.0 / 3, 0.9, 1.0}) {
    const double u = 1 - t;
    const Vec3 want =
        u * u * u * P[0] + 3 * u * u * t * P[1] + 3 * u * t * t * P[2] + t * t * t * P[3];
    EXPECT_NEAR((bezier_point(P, t) - want).norm(), 0.0, 1e-12) << t;
  }
  EXPECT_EQ(binomial(8, 4), 70.0);
  EXPECT_EQ(bezier_point(P, 0.0), P[0]);  // end points are interpolated exactly
  EXPECT_NEAR((bezier_point(P, 1.0) - P[3]).norm(), 0.0, 1e-15);
}

TEST(CmaBezier, StraightRunFliesAtVmaxAlongTheLine) {
  // Equally spaced collinear control points: the curve is the line at uniform speed.
  Tick k;
  k.agents = {agent_at({0, 0, 0})};
  k.members = {0};
  k.goals = {Vec3(10, 0, 0)};
  PlannerConfig c = bare_paper();
  c.bezier_order = 3;
  CmaPlanner p(c, 1);
  for (int tick = 0; tick < 7; ++tick) {
    const auto out = k.run(p);
    EXPECT_NEAR((out[0].v_setpoint_W - Vec3(1, 0, 0)).norm(), 0.0, 1e-12) << tick;
    k.agents[0].p_W += out[0].v_setpoint_W / 48.0;
    k.agents[0].v_W = out[0].v_setpoint_W;
  }
}

TEST(CmaBezier, SetpointIsTheChordToTheNextCurvePointOfThePredictedSteps) {
  // Inside a sphere's field the rule turns; predict the three steps by hand (paper rule:
  // v = vmax unit(unit(g - p) + unit(p - c)) while p is inside the region, else vmax unit(g - p)).
  const double dt = 0.1;
  const Vec3 c_obs(1, 0.3, 0), goal(10, 0, 0);
  auto in = [&](const Vec3& p) { return (p - c_obs).norm() <= 1.0; };
  Vec3 P[4] = {Vec3(0.2, 0, 0)};
  for (int i = 1; i <= 3; ++i) {
    Vec3 s = (goal - P[i - 1]).normalized();
    if (in(P[i - 1])) s += (P[i - 1] - c_obs).normalized();
    P[i] = P[i - 1] + dt * s.normalized();
  }
  Tick k;
  k.agents = {agent_at(P[0])};
  k.members = {0};
  k.goals = {goal};
  k.obstacles = {sphere_at(c_obs, 0.5)};
  PlannerConfig c = bare_paper();
  c.bezier_order = 3;
  CmaPlanner p(c, 1);
  Vec3 x = P[0];
  for (int m = 1; m <= 3; ++m) {
    const double t = m / 3.0, u = 1 - t;
    const Vec3 B =
        u * u * u * P[0] + 3 * u * u * t * P[1] + 3 * u * t * t * P[2] + t * t * t * P[3];
    const auto out = k.run(p, dt);
    EXPECT_NEAR((out[0].v_setpoint_W - (B - x) / dt).norm(), 0.0, 1e-9) << m;
    x += out[0].v_setpoint_W * dt;
    k.agents[0].p_W = x;
    k.agents[0].v_W = out[0].v_setpoint_W;
    k.t += dt;
  }
  EXPECT_NEAR((x - P[3]).norm(), 0.0, 1e-9);  // the last point of the curve is reached
}

// A busy scene: 7 vehicles of two communities around two obstacles, one moving.
Tick busy_scene() {
  Tick k;
  k.agents = {agent_at({1, 1, 1}, {0.2, 0, 0}, 0, 0.06),
              agent_at({1.3, 1.2, 1}, {0, 0.1, 0}, 0, 0.06),
              agent_at({1.1, 1.5, 1.2}, Vec3::Zero(), 0, 0.06),
              agent_at({1.6, 0.9, 0.9}, {0.1, 0.1, 0}, 0, 0.06),
              agent_at({2.2, 1.1, 1}, {-0.3, 0, 0}, 1, 0.06),
              agent_at({2.4, 1.4, 1}, Vec3::Zero(), 1, 0.06),
              agent_at({1.9, 1.3, 1.1}, {0, 0, 0.1}, 0, 0.06)};
  k.obstacles = {sphere_at({2.0, 2.0, 1}, 0.4, {0, -0.5, 0}), sphere_at({1.5, 0.2, 1}, 0.3)};
  k.members = {0, 1, 2, 3, 6};
  k.goals = {Vec3(5, 5, 1), Vec3(5, 5.5, 1), Vec3(5.5, 5, 1), Vec3(5.5, 5.5, 1), Vec3(6, 6, 1)};
  return k;
}

TEST(Cma, PermutingMembersPermutesTheOutputsExactly) {
  const PlannerConfig c = default_planner_config(PlannerType::Cma);
  Tick a = busy_scene();
  Tick b = a;
  const std::vector<int> perm = {3, 0, 4, 2, 1};  // b's slot s is a's slot perm[s]
  for (std::size_t s = 0; s < perm.size(); ++s) {
    b.members[s] = a.members[perm[s]];
    b.goals[s] = a.goals[perm[s]];
  }
  CmaPlanner pa(c, 5), pb(c, 5);
  for (int tick = 0; tick < 10; ++tick) {
    const auto oa = a.run(pa), ob = b.run(pb);
    for (std::size_t s = 0; s < perm.size(); ++s) {
      EXPECT_EQ(ob[s].v_setpoint_W, oa[perm[s]].v_setpoint_W) << tick << " " << s;
      EXPECT_EQ(ob[s].status, oa[perm[s]].status);
    }
    for (std::size_t s = 0; s < perm.size(); ++s) {  // move both worlds identically
      a.agents[a.members[s]].p_W += oa[s].v_setpoint_W / 48.0;
      a.agents[a.members[s]].v_W = oa[s].v_setpoint_W;
    }
    b.agents = a.agents;
    a.t += 1.0 / 48;
    b.t = a.t;
  }
}

TEST(Cma, RunsAreBitIdentical) {
  const auto run = [] {
    return kinematic::run(scenarios::swap_sides(default_planner_config(PlannerType::Cma)));
  };
  const kinematic::Result r1 = run(), r2 = run();
  ASSERT_EQ(r1.agents.size(), r2.agents.size());
  for (std::size_t i = 0; i < r1.agents.size(); ++i) {
    ASSERT_EQ(r1.agents[i].path_W.size(), r2.agents[i].path_W.size());
    for (std::size_t k = 0; k < r1.agents[i].path_W.size(); ++k)
      ASSERT_EQ(r1.agents[i].path_W[k], r2.agents[i].path_W[k]);
  }
}

TEST(Cma, SetpointsAreFiniteAndWithinVmaxForEveryType) {
  for (PlannerType type : {PlannerType::Cma, PlannerType::CmaPaper}) {
    PlannerConfig c = default_planner_config(type);
    c.vmax = 0.8;
    Tick k = busy_scene();
    CmaPlanner p(c, 5);
    for (int tick = 0; tick < 100; ++tick) {
      const auto out = k.run(p);
      for (std::size_t s = 0; s < out.size(); ++s) {
        ASSERT_TRUE(out[s].v_setpoint_W.allFinite());
        ASSERT_LE(out[s].v_setpoint_W.norm(), 0.8 + 1e-12);
        k.agents[k.members[s]].p_W += out[s].v_setpoint_W / 48.0;
        k.agents[k.members[s]].v_W = out[s].v_setpoint_W;
      }
      k.t += 1.0 / 48;
    }
  }
}

TEST(Cma, BadInputIsHeldNotCrashed) {
  Tick k;
  k.agents = {agent_at({0, 0, 0}), agent_at({std::nan(""), 0, 0})};
  k.members = {0, 1, 7};  // 7 is out of range
  k.goals = {Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(3, 0, 0)};
  CmaPlanner p(default_planner_config(PlannerType::Cma), 3);
  const auto out = k.run(p);
  EXPECT_TRUE(out[0].v_setpoint_W.allFinite());
  EXPECT_GT(out[0].v_setpoint_W.norm(), 0.0);
  EXPECT_EQ(out[1].v_setpoint_W, Vec3::Zero());
  EXPECT_EQ(out[2].status, PlanStatus::Stalled);
}

TEST(Cma, ArrivedStatusInsideTheTolerance) {
  Tick k;
  k.agents = {agent_at({0, 0, 0})};
  k.members = {0};
  k.goals = {Vec3(0.2, 0, 0)};
  CmaPlanner p(default_planner_config(PlannerType::Cma), 1);
  EXPECT_EQ(k.run(p)[0].status, PlanStatus::Arrived);
}

// Closest approach within `horizon` of a sphere at c moving at v_o to a vehicle at x flying at v.
double miss_distance(const Vec3& x, const Vec3& v, const Vec3& c, const Vec3& v_o, double horizon) {
  const Vec3 d = c - x, w = v_o - v;
  const double tau = std::clamp(-d.dot(w) / w.squaredNorm(), 0.0, horizon);
  return (d + tau * w).norm();
}

TEST(Cma, AFastCrosserOnACollisionCourseIsAvoided) {
  // A sphere (r 0.5) 3 m to the side, 1.2 m ahead, coming at 3 m/s. Safe miss distance:
  // r + vehicle radius + allowance/2 = 0.81 m.
  Tick k;
  k.agents = {agent_at({0, 0, 0}, {1, 0, 0}, 0, 0.06)};
  k.members = {0};
  k.goals = {Vec3(10, 0, 0)};
  k.obstacles = {sphere_at({1.2, 3.0, 0}, 0.5, {0, -3, 0})};
  const Vec3 c = k.obstacles[0].p_W, v_o = k.obstacles[0].v_W;
  PlannerConfig plain = default_planner_config(PlannerType::Cma);
  plain.bezier_order = 0;
  plain.interpolation = 0;
  plain.braking = false;
  plain.surface_guard = false;
  plain.max_accel = 0;  // one tick from rest: the slew limit would hide the rule's direction
  CmaPlanner p0(plain, 1);
  // The rule alone bends away but still passes 0.41 m from the centre.
  EXPECT_LT(miss_distance(k.agents[0].p_W, k.run(p0)[0].v_setpoint_W, c, v_o, 2.0), 0.81);

  PlannerConfig braking = plain;
  braking.braking = true;
  CmaPlanner p1(braking, 1);
  const auto out = k.run(p1);
  EXPECT_EQ(out[0].status, PlanStatus::Braking);
  EXPECT_GE(miss_distance(k.agents[0].p_W, out[0].v_setpoint_W, c, v_o, 2.0), 0.81);

  PlannerConfig guard = plain;
  guard.surface_guard = true;  // fleeing at least as fast as it closes in also clears it
  CmaPlanner p2(guard, 1);
  EXPECT_GE(miss_distance(k.agents[0].p_W, k.run(p2)[0].v_setpoint_W, c, v_o, 2.0), 0.81);
}

TEST(CmaEvasion, ACollisionCourseOutsideTheFieldIsBrakedFor) {
  // Vehicle at vmax along +x; a sphere (r 0.3) 0.8 m ahead and 1.6 m to the side crosses at
  // 2 m/s, so both reach (0.8, 0, 0) at t = 0.8 s (miss 0 if nothing changes). Its closing speed
  // is 2 * 1.6 / 1.79 = 1.79 m/s, so its field reaches 0.3 * 2 * 2.79 + 0.06 = 1.73 m < 1.79 m:
  // the field does not react yet. Safe miss: 0.3 + 0.06 + allowance/2 = 0.61 m.
  Tick k;
  k.agents = {agent_at({0, 0, 0}, {1, 0, 0}, 0, 0.06)};
  k.members = {0};
  k.goals = {Vec3(10, 0, 0)};
  k.obstacles = {sphere_at({0.8, 1.6, 0}, 0.3, {0, -2, 0})};
  const Vec3 c = k.obstacles[0].p_W, v_o = k.obstacles[0].v_W;
  // One tick: without the slew limit, which would keep the setpoint near its start (zero).
  PlannerConfig on = default_planner_config(PlannerType::Cma);
  on.max_accel = 0;
  PlannerConfig off = on;
  off.evasion = false;
  CmaPlanner p0(off, 1);
  const auto out0 = k.run(p0);
  EXPECT_EQ(out0[0].status, PlanStatus::Moving);
  EXPECT_LT(miss_distance(k.agents[0].p_W, out0[0].v_setpoint_W, c, v_o, 2.0), 0.61);

  CmaPlanner p1(on, 1);
  const auto out1 = k.run(p1);
  EXPECT_EQ(out1[0].status, PlanStatus::Braking);
  EXPECT_GE(miss_distance(k.agents[0].p_W, out1[0].v_setpoint_W, c, v_o, 2.0), 0.61);
}

// Closest surface distance over 4 s of a kinematic run at 48 Hz (the vehicle flies its setpoint:
// p += v dt; the obstacle flies its velocity) between k's first vehicle and first obstacle, whose
// surfaces touch at centre distance `contact`. `each` sees every tick's output before the move.
template <class Each = void (*)(const PlanOutput&)>
double kinematic_clearance(
    Tick& k, CmaPlanner& p, double contact, Each each = [](const PlanOutput&) {}) {
  double worst = std::numeric_limits<double>::infinity();
  const double dt = 1.0 / 48;
  for (int n = 0; n < 48 * 4; ++n) {
    const auto out = k.run(p, dt);
    each(out[0]);
    k.agents[0].p_W += out[0].v_setpoint_W * dt;
    k.agents[0].v_W = out[0].v_setpoint_W;
    k.obstacles[0].p_W += k.obstacles[0].v_W * dt;
    k.t += dt;
    worst = std::min(worst, (k.agents[0].p_W - k.obstacles[0].p_W).norm() - contact);
  }
  return worst;
}

// Closest surface distance over a kinematic run (p += v dt) of one vehicle parked at its goal
// while a sphere (r 0.5) comes straight at it at 1 m/s from 2 m away.
double parked_clearance(const PlannerConfig& c) {
  Tick k;
  k.agents = {agent_at({5, 5, 5}, Vec3::Zero(), 0, 0.06)};
  k.members = {0};
  k.goals = {Vec3(5, 5, 5)};
  k.obstacles = {sphere_at({7, 5, 5}, 0.5, {-1, 0, 0})};
  CmaPlanner p(c, 1);
  return kinematic_clearance(k, p, 0.56);
}

TEST(CmaEvasion, AVehicleParkedAtItsGoalDodgesAnObstacleThatClosesIn) {
  // Without evasion, goal_clearance shrinks the region that covers the goal, and so the vehicle
  // parked on it, to the obstacle itself: it never reacts and is run over. (The surface guard's
  // stopping band, which also acts outside a field, is switched off too: alone it recedes just
  // in time, measured 0.028 m clear.)
  PlannerConfig off = default_planner_config(PlannerType::Cma);
  off.evasion = false;
  off.guard_lag = 0.0;
  EXPECT_LT(parked_clearance(off), 0.0);
  EXPECT_GT(parked_clearance(default_planner_config(PlannerType::Cma)), 0.0);
  PlannerConfig band_only = off;
  band_only.guard_lag = default_planner_config(PlannerType::Cma).guard_lag;
  EXPECT_GT(parked_clearance(band_only), 0.0);
}

// Closest surface distance over a kinematic run of a vehicle flying to (20, 0, 2) at vmax while a
// sphere (r 0.4) chases it from 3 m behind at 2 m/s, 5 cm off its line. *braked_at: the centre
// distance at the first Braking tick (0 if none).
double chased_clearance(const PlannerConfig& c, double* braked_at) {
  Tick k;
  k.agents = {agent_at({0, 0, 2}, {1, 0, 0}, 0, 0.06)};
  k.members = {0};
  k.goals = {Vec3(20, 0, 2)};
  k.obstacles = {sphere_at({-3, 0.05, 2}, 0.4, {2, 0, 0})};
  CmaPlanner p(c, 1);
  *braked_at = 0.0;
  return kinematic_clearance(k, p, 0.46, [&](const PlanOutput& out) {
    if (out.status == PlanStatus::Braking && *braked_at == 0.0)
      *braked_at = (k.agents[0].p_W - k.obstacles[0].p_W).norm();
    EXPECT_LE(out.v_setpoint_W.norm(), c.vmax * (1 + 1e-12));
  });
}

TEST(CmaEvasion, AChaserFasterThanVmaxIsSeenBeforeItsFieldAndSteppedAsideFrom) {
  // The sphere's field reaches 0.4 * 2 * (1 + 2) + 0.06 = 2.46 m; closing at 1 m/s, it comes
  // within braking_horizon (2 s) of the safe miss distance (0.71 m) at about 2.7 m, outside its
  // field: the course threat is seen there, and a side step at vmax clears it.
  double braked_at = 0.0;
  EXPECT_GT(chased_clearance(default_planner_config(PlannerType::Cma), &braked_at), 0.0);
  EXPECT_GT(braked_at, 2.46);

  // Without braking, the field and the surface guard make the vehicle flee along the sphere's
  // path at vmax, which cannot outrun it: run over.
  PlannerConfig flee = default_planner_config(PlannerType::Cma);
  flee.braking = false;
  EXPECT_LT(chased_clearance(flee, &braked_at), 0.0);
}

TEST(CmaGuard, OutsideAShrunkFieldTheVehicleStopsClosingWithinItsStoppingDistance) {
  // As in worlds/scenarios/goal_near_obstacle.yaml: a still sphere (r 0.6) whose field
  // goal_clearance shrinks to 1.35 x its radius, because the goal lies 0.3 m beyond its surface.
  // The vehicle (r 0.06), 1.0 m from the centre (outside the shrunk field), flies at it at 1 m/s.
  // Stopping band: 0.3 s x 1 m/s + (1 m/s)^2 / (2 x 4 m/s^2) = 0.425 m > its gap of 0.34 m.
  Tick k;
  k.agents = {agent_at({14, 5, 1.5}, {1, 0, 0}, 0, 0.06)};
  k.members = {0};
  k.goals = {Vec3(15.9, 5, 1.5)};
  k.obstacles = {sphere_at({15, 5, 1.5}, 0.6, {0, 0, 0})};
  PlannerConfig on = default_planner_config(PlannerType::Cma);
  on.bezier_order = 0;  // the rule's setpoint itself, one tick
  on.max_accel = 4.0;
  CmaPlanner p1(on, 1);
  EXPECT_LE(k.run(p1)[0].v_setpoint_W.x(), 1e-12);

  PlannerConfig off = on;
  off.guard_lag = 0.0;  // no band: it keeps closing on the sphere at this distance (the slew
                        // limit lets a first setpoint grow by 4 m/s^2 x 1/48 s = 0.083 m/s)
  CmaPlanner p0(off, 1);
  EXPECT_GT(k.run(p0)[0].v_setpoint_W.x(), 0.05);
}

TEST(CmaGuard, TheVehicleGuardBandGrowsWithTheClosingSpeed) {
  // Two vehicles (r 0.06) 0.35 m apart surface to surface, closing at 2 m/s; the goal is beyond
  // the other one. The rule (separation bent right by tie_break, plus seeking) keeps a part
  // 0.11 / |s| > 0 toward it. The plain guard band (allowance/2 = 0.25 m) does not cover 0.35 m;
  // with guard_lag 0.3 s it is 0.25 + 0.3 * 2 = 0.85 m and the part toward it is removed.
  Tick k;
  k.agents = {agent_at({0, 0, 0}, {1, 0, 0}, 0, 0.06), agent_at({0.47, 0, 0}, {-1, 0, 0}, 1, 0.06)};
  k.members = {0};
  k.goals = {Vec3(10, 0, 0)};
  PlannerConfig c = default_planner_config(PlannerType::Cma);
  c.bezier_order = 0;
  c.interpolation = 0;
  c.max_accel = 0;  // one tick from rest
  c.guard_lag = 0.0;
  CmaPlanner p0(c, 1);
  EXPECT_GT(k.run(p0)[0].v_setpoint_W.x(), 0.1);
  c.guard_lag = 0.3;
  CmaPlanner p1(c, 1);
  EXPECT_LE(k.run(p1)[0].v_setpoint_W.x(), 1e-12);
}

}  // namespace
}  // namespace cmasim::planner

namespace cmasim::planner {
namespace {

// Smooth flight (issue 11): the setpoint of `cma` changes by at most max_accel x dt per update
// when nothing brakes, and reaches vmax from rest in vmax / max_accel.
TEST(CmaSmooth, SetpointSlewIsLimited) {
  Tick k;
  k.agents = {agent_at({0, 0, 0}, Vec3::Zero(), 0, 0.06)};
  k.members = {0};
  k.goals = {Vec3(20, 5, 0)};
  const PlannerConfig c = default_planner_config(PlannerType::Cma);
  ASSERT_GT(c.max_accel, 0.0);
  CmaPlanner p(c, 1);
  const double dt = 1.0 / 48;
  Vec3 v_prev = Vec3::Zero();
  for (int n = 0; n < 48 * 2; ++n) {
    const auto out = k.run(p, dt);
    ASSERT_NE(out[0].status, PlanStatus::Braking);
    EXPECT_LE((out[0].v_setpoint_W - v_prev).norm(), c.max_accel * dt * (1 + 1e-12)) << n;
    v_prev = out[0].v_setpoint_W;
    k.agents[0].p_W += v_prev * dt;
    k.agents[0].v_W = v_prev;
    k.t += dt;
  }
  EXPECT_NEAR(v_prev.norm(), c.vmax, 1e-6);  // 0.25 s at 4 m/s^2 to reach 1 m/s
}

// soft_flock: separation grows from zero at the allowance boundary (gap = allowance) instead of
// jumping to a unit vector; the published rule jumps.
TEST(CmaSmooth, SoftSeparationGrowsFromZeroAtTheAllowance) {
  auto separation = [](bool soft, double gap) {
    Tick k;
    const double r = 0.06;
    k.agents = {agent_at({0, 0, 0}, Vec3::Zero(), 0, r),
                agent_at({gap + 2 * r, 0, 0}, Vec3::Zero(), 0, r)};
    k.members = {0, 1};
    k.goals = {Vec3(0, 10, 0), Vec3(0.2, 10, 0)};
    PlannerConfig c = default_planner_config(PlannerType::Cma);
    c.soft_flock = soft;
    c.tie_break = false;
    CmaPlanner p(c, 2);
    k.run(p);
    return p.terms(0, k.agents[0].p_W, k.agents[0].v_W).separation;
  };
  EXPECT_NEAR(separation(true, 0.499).norm(), 0.002, 1e-9);  // (0.5 - 0.499) / 0.5
  EXPECT_NEAR(separation(true, 0.25).norm(), 0.5, 1e-9);
  EXPECT_NEAR(separation(true, 0.25).x(), -0.5, 1e-9);  // away from the neighbour
  EXPECT_NEAR(separation(false, 0.499).norm(), 1.0, 1e-12);
}

}  // namespace
}  // namespace cmasim::planner
