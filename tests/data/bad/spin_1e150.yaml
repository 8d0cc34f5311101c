# expect: 5:5: the obstacle spins at 1e+150 rad/s
duration: 1
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: box, size: [0.4, 0.4, 0.4], position: [2, 2, 2], angular_velocity: [0, 0, 1e150]}
