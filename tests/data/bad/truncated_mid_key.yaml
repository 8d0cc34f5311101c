# expect: 16:*: YAML syntax error: end of map flow not found
# worlds/default.yaml cut in the middle of a flow map key (no newline at the end)
name: room
seed: 7
duration: 60
physics: {rate: 240, gravity: [0, 0, -9.81]}
arena: {size: [24, 18, 10]}
obstacles:
  - {shape: box, size: [1, 1, 2], position: [12, 9, 5], velocity: [0.4, -0.3, 0.2]}
  - {shape: cylinder, radius: 0.4, height: 1.5, position: [7, 6, 3], velocity: [0, 0.5, 0.1]}
  - {random: {count: 18, shape: sphere, radius: [0.3, 0.7], speed: [0.3, 1.0]}}
communities:
  - {name: alpha, model: crazyflie2, count: 5, start: [1.5, 1.5, 1.5], spacing: 0.5,
     goal: [21.5, 15.5, 8], tolerance: 0.25}
planner: {type: cma, rate: 48, vmax: 1.0}
record: {ra