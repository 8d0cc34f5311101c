# expect: 5:14: random block: cannot place obstacle
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {random: {count: 100, shape: sphere, radius: 0.5}}
