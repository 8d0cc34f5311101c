# Failure mode: symmetric head-on meeting. Two single-drone communities fly toward each other
# along the same line; summed separation and seeking cancel exactly, so the published rule
# stalls (or collides). `cma` breaks the tie deterministically: both keep right.
# Kinematic twin: tests/planner/scenarios.hpp head_on().
name: head_on
seed: 1
duration: 60
arena: {size: [20, 10, 3]}
communities:
  - {name: east, model: crazyflie2, count: 1, start: [2, 5, 1.5], goal: [18, 5, 1.5], tolerance: 0.25}
  - {name: west, model: crazyflie2, count: 1, start: [18, 5, 1.5], goal: [2, 5, 1.5], tolerance: 0.25}
planner: {type: cma, rate: 48, vmax: 1.0}
