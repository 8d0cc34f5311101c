#include "cmasim/planner/straight_planner.hpp"

#include <algorithm>

namespace cmasim::planner {

void StraightPlanner::plan(const Snapshot& snapshot, const CommunityTask& task, double /*dt*/,
                           std::span<PlanOutput> out) {
  for (std::size_t i = 0; i < task.members.size(); ++i) {
    const AgentState& agent = snapshot.agents[task.members[i]];
    const Vec3 to_goal_W = task.goals_W[i] - agent.p_W;
    const double distance = to_goal_W.norm();
    PlanOutput& o = out[i];
    if (distance <= task.tolerance * 0.2 || distance == 0.0) {
      // Hold: a zero setpoint lets the controller hover in place.
      o.v_setpoint_W.setZero();
      o.status = distance <= task.tolerance ? PlanStatus::Arrived : PlanStatus::Moving;
      continue;
    }
    // Linear ramp inside the braking distance: speed = vmax * d / d_brake.
    const double speed = config_.vmax * std::min(1.0, distance / config_.braking_distance);
    o.v_setpoint_W = to_goal_W * (speed / distance);
    o.status = distance <= task.tolerance ? PlanStatus::Arrived : PlanStatus::Moving;
  }
}

}  // namespace cmasim::planner
