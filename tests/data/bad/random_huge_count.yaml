# expect: 5:22: 'count' must be in [0, 100000], got 1e9
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {random: {count: 1e9, shape: sphere, radius: [0.1, 0.2]}}
