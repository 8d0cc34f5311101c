# Failure mode: a fast crosser. A sphere (r 0.5) crosses the drone's path at 3 x vmax, timed to
# arrive where the drone would be flying straight. A field that only reacts once the drone is
# inside it is too late; `cma` grows the field with the closing speed and brakes or steps aside
# when its course would meet the crosser.
# Kinematic twin: tests/planner/scenarios.hpp fast_crosser().
name: fast_crosser
seed: 1
duration: 40
arena: {size: [20, 50, 3]}
obstacles:
  - {shape: sphere, radius: 0.5, position: [10, 44, 1.5], velocity: [0, -3, 0], mass: 1}
communities:
  - {name: alpha, model: crazyflie2, count: 1, start: [2, 20, 1.5], goal: [18, 20, 1.5], tolerance: 0.25}
planner: {type: cma, rate: 48, vmax: 1.0}
