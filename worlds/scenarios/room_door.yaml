# Failure mode: two rooms joined by one door (1 m wide, 2 m high) far off the straight line
# between start and goal: the wall between them is a local minimum for a reactive goal term.
# `cma` follows the geodesic through the door, single file; cma-paper presses against the wall.
name: room_door
seed: 1
duration: 90
arena: {size: [14, 10, 3]}
obstacles:
  # The wall at x = 7 (0.3 m thick): south part, north part, lintel over the door y in [7, 8].
  - {shape: box, size: [0.3, 7, 3], position: [7, 3.5, 1.5], mass: 0}
  - {shape: box, size: [0.3, 2, 3], position: [7, 9, 1.5], mass: 0}
  - {shape: box, size: [0.3, 1, 1], position: [7, 7.5, 2.5], mass: 0}
communities:
  - {name: alpha, model: crazyflie2, count: 3, start: [2, 2, 1.2], spacing: 0.6,
     goal: [12, 2, 1.2], tolerance: 0.25}
planner: {type: cma, rate: 48, vmax: 1.0}
