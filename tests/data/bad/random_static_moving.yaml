# expect: 5:54: static random obstacles (mass 0) cannot have a speed
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {random: {count: 3, radius: 0.2, mass: 0, speed: [0, 1]}}
