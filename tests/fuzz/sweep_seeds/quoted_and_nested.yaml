worlds: [tiny.yaml]
grid:
  name: [a1, "1", 1]
  planner.weights.cohesion: [0.5]
  obstacles.0.random.count: [1, 2]
seeds: [1, 2]
