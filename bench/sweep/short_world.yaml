# Six drones cross a room past 30 floating spheres: about 2 s of compute per run on this
# machine, so a run's process start, loading and file writing are a small part of it.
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
