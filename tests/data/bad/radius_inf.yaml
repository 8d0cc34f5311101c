# expect: 5:29: 'radius' must be finite, got .inf
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: sphere, radius: .inf, position: [2, 2, 2]}
