#pragma once
// Observers see the simulation after each physics step, read-only. Recorders, renderers and
// invariant checkers are observers; none of them can change what is simulated.
#include "cmasim/spec/sim_state.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim {

class SimObserver {
 public:
  virtual ~SimObserver() = default;
  // Before the first step, with the initial state (t = 0).
  virtual void on_start(const WorldSpec& /*spec*/, const SimState& /*state*/) {}
  // After every physics step, with the state after it.
  virtual void on_step(const WorldSpec& /*spec*/, const SimState& /*state*/) {}
  // Once, when the run ends; `complete` is false for an interrupted or failed run.
  virtual void on_finish(const WorldSpec& /*spec*/, const SimState& /*state*/, bool /*complete*/) {}
};

}  // namespace cmasim
