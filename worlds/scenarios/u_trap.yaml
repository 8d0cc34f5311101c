# Failure mode: U-shaped trap (local minimum). The U opens toward the drone and the goal lies
# behind its base; inside the cup, repulsion and attraction balance. `cma` detects the stall and
# escapes by boundary following. Walls are static (mass 0) and span the arena height.
# Kinematic twin: tests/planner/scenarios.hpp u_trap().
name: u_trap
seed: 1
duration: 90
arena: {size: [20, 12, 3]}
obstacles:
  - {shape: box, size: [0.4, 4.4, 3], position: [10, 6, 1.5], mass: 0}
  - {shape: box, size: [3.4, 0.4, 3], position: [8.5, 4, 1.5], mass: 0}
  - {shape: box, size: [3.4, 0.4, 3], position: [8.5, 8, 1.5], mass: 0}
communities:
  - {name: alpha, model: crazyflie2, count: 1, start: [3, 6, 1.5], goal: [17, 6, 1.5], tolerance: 0.25}
planner: {type: cma, rate: 48, vmax: 1.0}
