# Failure mode: two communities of four (2 x 2, 0.6 m apart) swap sides head-on. Separation
# also acts between communities; the published rule lets the flocks collide in the middle.
# Kinematic twin: tests/planner/scenarios.hpp swap_sides() (the same start/goal pairs; the loader
# lays a grid of 4 out as 2 x 2 from `start` toward +x and +y, goals keep the start offsets).
name: swap_sides
seed: 1
duration: 90
arena: {size: [20, 10, 3]}
communities:
  - {name: east, model: crazyflie2, count: 4, start: [2, 4.7, 1.5], spacing: 0.6,
     goal: [17, 4.7, 1.5], tolerance: 0.25, formation: grid}
  - {name: west, model: crazyflie2, count: 4, start: [17.4, 4.7, 1.5], spacing: 0.6,
     goal: [2.4, 4.7, 1.5], tolerance: 0.25, formation: grid}
planner: {type: cma, rate: 48, vmax: 1.0}
