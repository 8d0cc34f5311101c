# expect: 5:13: an obstacle of this random block moves at
duration: 1
arena: {size: [10, 10, 10]}
obstacles:
  - random: {count: 3, shape: sphere, radius: [0.1, 0.2], speed: [1e300, 1e300]}
