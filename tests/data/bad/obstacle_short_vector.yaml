# expect: 5:44: expected 3 numbers [x, y, z] for 'position', got 2
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: sphere, radius: 0.5, position: [2, 2]}
