# Every key of the world format, with values the loader tests check one by one.
name: full
seed: 42
duration: 12.5
physics: {rate: 480, gravity: [0, 0, -9.8]}
arena: {size: [20, 10, 6], restitution: 0.9, friction: 0.1}
obstacles:
  - {shape: sphere, radius: 0.5, position: [6, 5, 3], velocity: [1.5, 0, 0], mass: 2}
  - {shape: box, size: [1, 2, 3], position: [12, 4, 2], orientation_deg: [0, 0, 90],
     angular_velocity: [0, 0, 0.5], gravity: true, restitution: 0.5, friction: 0.3}
  - {shape: cylinder, radius: 0.3, height: 2, position: [18, 8, 1], mass: 0}
  - {shape: mesh, file: tetra.obj, scale: 2.0, position: [4, 8, 2]}
  - {random: {count: 6, shape: box, size: [0.2, 0.4], speed: [0.5, 1.0], mass: [1, 3],
              region: [[10, 5, 1], [20, 10, 5]]}}
  - {shape: mesh, file: ./tetra.obj, scale: 2, position: [2, 8, 2]}
communities:
  - {name: alpha, model: crazyflie2, count: 5, start: [1, 1, 1], spacing: 0.4, goal: [15, 8, 4],
     tolerance: 0.3}
  - name: beta
    model: tiny_quad.yaml
    count: 2
    start: [1, 8, 4]
    goal: [10, 2, 2]
    spacing: 0.6
    formation: none
    planner: {vmax: 2.5, weights: {goal: 3}}
  - name: gamma
    model: crazyflie2
    count: 1
    start: [8, 2, 1]
    goal: [8, 8, 1]
    planner: {type: cma-paper, rate: 24}
planner: {type: cma, rate: 48, vmax: 1.5, allowance: 0.7, weights: {separation: 2}}
record: {rate: 30}
render:
  width: 320
  height: 240
  fps: 25
  cameras:
    - {name: side, position: [10, -5, 3], look_at: [10, 5, 3], fov: 50}
    - {name: high, position: [10, 5, 20], look_at: [10, 5, 0]}
