duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {random: {count: 100000, radius: 0.001}}
