#pragma once
// PyPlanner: the ExternalPlanner that asks Python callbacks for setpoints, one callback per
// external community (None: that community holds the setpoints given with set_setpoints).
// Each call gets a cmasim.Snapshot: read-only numpy views of buffers filled from the tick's
// planner snapshot, made once and refilled at every call.
#include <functional>
#include <memory>
#include <vector>

#include "bindings.hpp"
#include "cmasim/engine/external_planner.hpp"

namespace cmasim::python {

// What a callback sees: the members' and everyone's state at this planner tick.
struct Snapshot {
  double t = 0.0;          // simulated time [s]
  double dt = 0.0;         // the planner period [s]
  double vmax = 0.0;       // speed limit of a setpoint [m/s]
  double tolerance = 0.0;  // goal tolerance [m]
  int community = 0;
  std::string community_name;
  py::object members;                   // (n,) drone indices
  py::object position, velocity, goal;  // (n, 3) of the members [m], [m/s], [m]
  py::object drones_position, drones_velocity, drones_radius, drones_community;
  py::object obstacles_position, obstacles_velocity, obstacles_quaternion, obstacles_half_extents,
      obstacles_bounding_radius, obstacles_shape;
  py::tuple arena_min, arena_max;
};

struct SnapshotBuffers;

class PyPlanner final : public ExternalPlanner {
 public:
  explicit PyPlanner(std::shared_ptr<const WorldSpec> spec);
  ~PyPlanner() override;

  // Sets the callback of one external community (None: hold its setpoints). Raises ValueError
  // for a community that is not external, TypeError for something not callable.
  void set_callback(int community, py::object callback);
  bool has_callback(int community) const;
  // Called (with the GIL) before each callback, e.g. to refresh the simulation's views.
  std::function<void()> before_call;

  void plan(int community, const planner::Snapshot& snapshot, const planner::CommunityTask& task,
            double dt, std::span<Vec3> v_setpoint_W) override;

 private:
  py::object& snapshot_for(int community, const planner::Snapshot& snapshot,
                           const planner::CommunityTask& task);

  std::shared_ptr<const WorldSpec> spec_;
  std::vector<py::object> callbacks_;  // per community
  std::vector<py::object> snapshots_;  // per community, made at its first call
  std::shared_ptr<SnapshotBuffers> buffers_;
};

// Community by index or name; raises IndexError/KeyError, and TypeError for anything that is
// neither (a float, None).
int community_index(const WorldSpec& spec, const py::object& community);

void bind_snapshot(py::module_& m);

}  // namespace cmasim::python
