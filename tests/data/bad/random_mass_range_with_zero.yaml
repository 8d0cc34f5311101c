# expect: 5:44: a random block's mass is either 0
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {random: {count: 3, radius: 0.2, mass: [0, 2]}}
