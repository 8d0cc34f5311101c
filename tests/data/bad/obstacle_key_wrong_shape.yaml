# expect: 5:35: key 'radius' does not apply to a box obstacle
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: box, size: [1, 1, 1], radius: 0.5, position: [2, 2, 2]}
