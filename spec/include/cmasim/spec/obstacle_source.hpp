#pragma once
// ObstacleSource: where communities whose planner block says `obstacles: perceived` get their
// obstacles from. The engine knows only this interface; the perception layer (perception/,
// which takes depth frames and runs the blob pipeline) implements it, and whoever runs the
// simulation (run_job, for `cmasim run`, `cmasim render` and Python) attaches it. So the
// dependency points from perception to spec, never back: the engine links neither the depth
// sensor nor OpenCV.
//
// Called at the start of the plan stage of every tick, before any planner runs, with the state
// the last step produced (what the planners see too). The obstacles are plain planner data
// (planner/types.hpp), the same the truth path fills: the planner cannot tell them apart and
// never sees the sensor. Implementations must not allocate.
#include <cstddef>
#include <span>

#include "cmasim/planner/types.hpp"
#include "cmasim/spec/sim_state.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim {

class ObstacleSource {
 public:
  virtual ~ObstacleSource() = default;
  // The largest number of obstacles obstacles() returns (planners are prepared for it).
  virtual std::size_t capacity() const = 0;
  // Sees the world: takes the frames that are due, detects and tracks.
  virtual void sense(const WorldSpec& spec, const SimState& state) = 0;
  // What community `community` plans on now (valid until the next sense()).
  virtual std::span<const planner::ObstacleState> obstacles(int community) const = 0;
};

}  // namespace cmasim
