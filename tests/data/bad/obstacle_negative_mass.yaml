# expect: 5:61: 'mass' must be >= 0 kg, got -1
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: sphere, radius: 0.5, position: [2, 2, 2], mass: -1}
