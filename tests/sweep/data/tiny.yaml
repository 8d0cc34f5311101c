# A world that runs in a fraction of a second, for the sweep tests: two drones cross a small
# room past three floating spheres (placed from the seed).
name: tiny
seed: 1
duration: 4
arena: {size: [6, 4, 3]}
obstacles:
  - {random: {count: 3, shape: sphere, radius: 0.2, speed: [0.2, 0.5], region: [[2, 0, 0], [4, 4, 3]]}}
communities:
  - {name: pair, model: crazyflie2, count: 2, start: [0.8, 1.5, 1.5], spacing: 0.8,
     goal: [3.2, 2.0, 1.5], tolerance: 0.3}
planner: {type: cma, rate: 48, vmax: 1.0}
record: {rate: 20}
