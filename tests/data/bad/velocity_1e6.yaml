# expect: 5:5: the obstacle moves at 1e+06 m/s, faster than the physics resolves at 240 Hz: at most 768 m/s
duration: 1
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: sphere, radius: 0.2, position: [2, 2, 2], velocity: [1e6, 0, 0]}
