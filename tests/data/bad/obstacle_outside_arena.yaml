# expect: 5:5: is outside the arena
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: sphere, radius: 0.5, position: [2, 2, 7]}
