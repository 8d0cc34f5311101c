# expect: 5:5: the obstacle moves at 1e+300 m/s, faster than the physics resolves at 240 Hz
duration: 1
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: sphere, radius: 0.2, position: [2, 2, 2], velocity: [1e300, 0, 0]}
