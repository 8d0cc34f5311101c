# Failure mode: a gap of 2.5 x the allowance (1.25 m, surface to surface) in a row of cylinders
# that otherwise spans the arena (the other gaps are 5 cm; the outer cylinders stand in the
# walls). Three drones of one community (a 2-column grid, 0.7 m apart) must pass it single file
# without touching.
# Kinematic twin: tests/planner/scenarios.hpp gap().
name: gap
seed: 1
duration: 90
arena: {size: [20, 11, 3]}
obstacles:
  - {shape: cylinder, radius: 0.5, height: 3, position: [10, 4.375, 1.5], mass: 0}
  - {shape: cylinder, radius: 0.5, height: 3, position: [10, 3.325, 1.5], mass: 0}
  - {shape: cylinder, radius: 0.5, height: 3, position: [10, 2.275, 1.5], mass: 0}
  - {shape: cylinder, radius: 0.5, height: 3, position: [10, 1.225, 1.5], mass: 0}
  - {shape: cylinder, radius: 0.5, height: 3, position: [10, 0.175, 1.5], mass: 0}
  - {shape: cylinder, radius: 0.5, height: 3, position: [10, 6.625, 1.5], mass: 0}
  - {shape: cylinder, radius: 0.5, height: 3, position: [10, 7.675, 1.5], mass: 0}
  - {shape: cylinder, radius: 0.5, height: 3, position: [10, 8.725, 1.5], mass: 0}
  - {shape: cylinder, radius: 0.5, height: 3, position: [10, 9.775, 1.5], mass: 0}
  - {shape: cylinder, radius: 0.5, height: 3, position: [10, 10.825, 1.5], mass: 0}
communities:
  - {name: alpha, model: crazyflie2, count: 3, start: [3, 4.8, 1.5], spacing: 0.7,
     goal: [17, 4.8, 1.5], tolerance: 0.25, formation: grid}
planner: {type: cma, rate: 48, vmax: 1.0, allowance: 0.5}
