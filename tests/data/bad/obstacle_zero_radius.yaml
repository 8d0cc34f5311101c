# expect: 5:29: 'radius' must be > 0 m, got 0
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: sphere, radius: 0, position: [2, 2, 2]}
