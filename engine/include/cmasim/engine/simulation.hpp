#pragma once
// Simulation: steps a SimState through the world a WorldSpec describes.
//
// One tick (one physics step of h = 1 / physics.rate) runs, in this order:
//   1. sense   - read every body's pose and velocity from the physics world into SimState;
//   2. plan    - if a planner tick is due (every 1 / planner.rate), build ONE snapshot of all
//                drones and obstacles, let every community's planner compute all its members'
//                setpoints from it, then commit them all (results do not depend on drone order);
//   3. control - the cascaded controller turns each setpoint into rotor speed commands;
//                motors follow with a first-order lag, clamped to [0, max_rpm];
//   4. physics - apply each rotor's thrust at its hub, the yaw reaction torques and drag, then
//                advance Bullet by exactly one internal step of h (or by n equal substeps,
//                each one internal step, while a fast obstacle would otherwise cross more
//                than a quarter of its smallest half-extent per step);
//   5. record  - sense the new state, check it for NaN/Inf, detect contacts that started, and
//                hand the state to the observers (recorders, renderers).
// After construction the tick allocates nothing.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "cmasim/spec/observer.hpp"
#include "cmasim/spec/sim_state.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim {

enum class StepStatus : std::uint8_t {
  Running,   // more to do
  Finished,  // duration reached, or every drone has reached its goal
  Diverged,  // a NaN/Inf appeared: see Simulation::failure()
};

class Simulation {
 public:
  // Builds the physics world. The spec must outlive the simulation.
  explicit Simulation(const WorldSpec& spec);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Observers are called in the order added; they must outlive the simulation.
  void add_observer(SimObserver* observer);

  // Runs one tick (see above).
  StepStatus step();

  const WorldSpec& spec() const { return spec_; }
  const SimState& state() const { return state_; }
  // Kinetic energy [J] and linear momentum [kg m/s] of all obstacles now.
  double obstacle_kinetic_energy() const;
  Vec3 obstacle_momentum() const;
  // True if Bullet has put any body to sleep (it never should).
  bool any_body_asleep() const;
  // For invariant checkers. The deepest overlap of each body now: out[k] is drone k for
  // k < drones, then obstacle k - drones. out.size() must be drones + obstacles.
  void penetrations(std::span<BodyPenetration> out) const;
  // The impulse [N s] that static bodies (arena walls and static obstacles) gave the moving
  // obstacles during the last step. In a world without drones or gravity on the obstacles,
  // obstacle momentum changes by exactly this much per step. Tracking starts with the first
  // call: call it once before the first step.
  Vec3 static_impulse_on_obstacles() const;
  // Human-readable reason of a Diverged status, naming the body and the tick.
  const std::string& failure() const { return failure_; }

 private:
  class Impl;
  const WorldSpec& spec_;
  SimState state_;
  std::string failure_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cmasim
