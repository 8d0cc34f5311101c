# expect: 5:5: expected a map for an obstacle, got '5'
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - 5
