# A hall of static pillars (mass 0: they never move) under gravity, crossed by three 1 kg
# quadrotors with the paper's CMA exactly as published.
name: pillars
seed: 3
duration: 120
arena: {size: [30, 12, 5], friction: 0.5}
obstacles:
  - {shape: cylinder, radius: 0.5, height: 5, position: [8, 3, 2.5], mass: 0}
  - {shape: cylinder, radius: 0.5, height: 5, position: [8, 9, 2.5], mass: 0}
  - {shape: cylinder, radius: 0.5, height: 5, position: [15, 6, 2.5], mass: 0}
  - {shape: cylinder, radius: 0.5, height: 5, position: [22, 3, 2.5], mass: 0}
  - {shape: cylinder, radius: 0.5, height: 5, position: [22, 9, 2.5], mass: 0}
  - {shape: box, size: [1, 1, 1], position: [15, 2, 0.5], gravity: true, friction: 0.5}
communities:
  - {name: heavy, model: quad1kg, count: 3, start: [2, 4, 1.5], spacing: 1.0, goal: [27, 6, 2],
     formation: none, tolerance: 0.5}
planner: {type: cma-paper, rate: 24, vmax: 1.2}
record: {rate: 20}
