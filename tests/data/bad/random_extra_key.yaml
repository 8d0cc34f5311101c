# expect: 5:5: a random block must be the only key of its entry
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {random: {count: 3}, mass: 2}
