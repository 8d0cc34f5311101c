# A small world for the export tests (MCAP, TUM, replay page): two communities, every obstacle
# shape (a tumbling box, so orientations are far from identity), a static mesh, short.
name: export-check
seed: 11
duration: 3
physics: {rate: 240}
arena: {size: [8, 6, 4]}
obstacles:
  - {shape: box, size: [0.6, 0.4, 0.8], position: [4, 3, 2], velocity: [0.3, -0.2, 0.1],
     orientation_deg: [30, 20, 40], angular_velocity: [1.5, -0.8, 2.0]}
  - {shape: sphere, radius: 0.35, position: [2.5, 4.5, 1.5], velocity: [0.8, 0, 0]}
  - {shape: cylinder, radius: 0.3, height: 1.0, position: [6, 1.5, 2], velocity: [0, 0.4, 0]}
  - {shape: mesh, file: ../../../models/meshes/crate.obj, scale: 0.5, position: [1.5, 1.5, 0.5], mass: 0}
communities:
  - {name: alpha, model: crazyflie2, count: 2, start: [0.8, 2.5, 1.0], spacing: 0.5, goal: [7.2, 3.0, 2.0]}
  - {name: beta, model: crazyflie2, count: 2, start: [7.2, 0.8, 1.0], spacing: 0.5, goal: [0.8, 5.0, 2.5]}
planner: {type: cma, vmax: 1.0}
record: {rate: 30}
render: {width: 160, height: 120, fps: 4}
