# expect: 5:14: does not fit in the region
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {random: {count: 1, shape: sphere, radius: 0.5, region: [[0, 0, 0], [0.8, 4, 4]]}}
