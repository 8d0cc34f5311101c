#pragma once
// Setpoints from outside the simulator (Python, docs/python.md), for the communities whose
// world file says `planner: {type: external}`. The engine keeps, per such community, the
// setpoints last given; at each of the community's planner ticks it asks the ExternalPlanner
// set on the Simulation (if any) for new ones, checks them and commits them together with the
// built-in planners' outputs of that tick (one snapshot, then all commit).
#include <span>

#include "cmasim/planner/types.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim {

class ExternalPlanner {
 public:
  virtual ~ExternalPlanner() = default;
  // Writes one velocity setpoint [m/s] per member of `community` (in task.members order, which
  // is the order of WorldSpec::drones) into v_setpoint_W, which holds the previous ones on
  // entry. `snapshot` is the one every planner of this tick reads; dt is the planner period [s].
  // An exception thrown here propagates out of Simulation::step before anything has moved.
  virtual void plan(int community, const planner::Snapshot& snapshot,
                    const planner::CommunityTask& task, double dt,
                    std::span<Vec3> v_setpoint_W) = 0;
};

// How far above vmax a setpoint's speed may be: the rounding of a computation that scales a
// vector to exactly vmax, relative [-].
inline constexpr double kExternalSpeedSlack = 1e-9;

}  // namespace cmasim
