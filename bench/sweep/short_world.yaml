# Six drones cross a room past 30 floating spheres; they arrive after about 14 s simulated, and
# a run takes about 0.12 s on this machine (2026-12-24, Release). The comment used to say 2 s:
# the simulator got faster, so the sweep's own fixed costs (start-up, validating the cells,
# the tables and sweep.png, about 50 ms) and the last run that ends alone are now a visible
# part of the comparison (docs/sweep.md).
name: short_world
seed: 1
duration: 30
arena: {size: [12, 8, 4]}
obstacles:
  - {random: {count: 30, shape: sphere, radius: [0.2, 0.4], speed: [0.3, 1.0], region: [[3, 0, 0], [9, 8, 4]]}}
communities:
  - {name: six, model: crazyflie2, count: 6, start: [1, 2, 2], spacing: 0.7,
     goal: [9.5, 5, 2], tolerance: 0.3}
planner: {type: cma, rate: 48, vmax: 1.0}
record: {rate: 30}
