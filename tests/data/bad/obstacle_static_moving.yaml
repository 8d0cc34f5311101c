# expect: 5:5: a static obstacle (mass 0) cannot have a velocity
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: sphere, radius: 0.5, position: [2, 2, 2], mass: 0, velocity: [1, 0, 0]}
