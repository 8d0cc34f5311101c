# expect: 5:68: 4 of 4 goals are outside the arena
duration: 10
arena: {size: [4, 4, 4]}
communities:
  - {name: a, model: crazyflie2, count: 4, start: [1, 1, 1], goal: [2, 2, 0.01]}
