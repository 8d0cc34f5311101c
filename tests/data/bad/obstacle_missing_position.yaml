# expect: 5:5: missing required key 'position' in an obstacle
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: sphere, radius: 0.5}
