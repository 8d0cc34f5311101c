worlds: [tiny.yaml]
grid:
  planner.vmax: [1, 1.0]
  arena.size: [[6, 4, 3], [6.0, 4, 3e0]]
points:
  - {planner.vmax: 1e0, arena.size: [6, 4, 3]}
  - {planner.type: straight, communities.0.count: 2}
seeds: {from: 1, to: 3}
metrics: [success, communities.0.path_ratio]
