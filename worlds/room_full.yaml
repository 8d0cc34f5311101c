# The world-format example: the paper's room with one obstacle of every kind, a random field of
# floating spheres and five Crazyflies crossing corner to corner. See docs/world-format.md.
name: room-full
seed: 7
duration: 60                                       # s of simulated time
physics: {rate: 240, gravity: [0, 0, -9.81]}       # Hz, m/s^2
arena: {size: [24, 18, 10]}                        # m: the box [0,24] x [0,18] x [0,10]
obstacles:
  - {shape: sphere, radius: 0.5, position: [6, 9, 3], velocity: [1.5, 0, 0], mass: 2}
  - {shape: box, size: [1, 1, 2], position: [12, 4, 1], velocity: [0, 1, 0]}
  - {shape: cylinder, radius: 0.3, height: 2, position: [18, 12, 1]}
  - {shape: mesh, file: ../models/meshes/crate.obj, scale: 1.0, position: [4, 14, 2],
     orientation_deg: [0, 0, 30]}
  - {random: {count: 30, shape: sphere, radius: [0.2, 0.6], speed: [0.5, 2.0]}}
communities:
  - {name: alpha, model: crazyflie2, count: 5, start: [1, 1, 1], spacing: 0.4, goal: [22, 16, 8],
     tolerance: 0.25}
planner: {type: straight, rate: 48, vmax: 1.0}
record: {rate: 60}
render:
  width: 640
  height: 480
  fps: 30
  cameras:
    - {name: side, position: [12, -8, 5], look_at: [12, 9, 4], fov: 60}
