#pragma once
// Small builders shared by the planner tests.
#include <vector>

#include "cmasim/planner/cma_planner.hpp"

namespace cmasim::planner::testing {

// The paper's rule alone: no smoothing, static fields, no extensions.
inline PlannerConfig bare_paper() {
  PlannerConfig c = default_planner_config(PlannerType::CmaPaper);
  c.interpolation = 0.0;
  c.bezier_order = 0;
  c.motion_gain = 0.0;
  return c;
}

inline AgentState agent_at(Vec3 p, Vec3 v = Vec3::Zero(), int community = 0, double r = 0.0) {
  AgentState a;
  a.p_W = p;
  a.v_W = v;
  a.community = community;
  a.radius = r;
  return a;
}

inline ObstacleState sphere_at(Vec3 p, double r, Vec3 v = Vec3::Zero()) {
  ObstacleState o;
  o.shape = ObstacleShape::Sphere;
  o.p_W = p;
  o.v_W = v;
  o.half_extents_O = Vec3::Constant(r);
  o.bounding_radius = r;
  return o;
}

// One tick of `planner` for the members listed (all of community 0 unless given).
struct Tick {
  std::vector<AgentState> agents;
  std::vector<ObstacleState> obstacles;
  std::vector<int> members;
  std::vector<Vec3> goals;
  double t = 0.0;
  ArenaBounds arena{Vec3::Zero(), Vec3(100, 100, 100)};

  std::vector<PlanOutput> run(Planner& planner, double dt = 1.0 / 48) const {
    std::vector<PlanOutput> out(members.size());
    planner.plan(Snapshot{t, agents, obstacles, arena}, CommunityTask{members, goals, 0.25}, dt,
                 out);
    return out;
  }
};

}  // namespace cmasim::planner::testing
