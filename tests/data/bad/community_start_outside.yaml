# expect: 5:51: 2 of 4 starts are outside the arena [4, 4, 4], first drone 2 of community 'a'
duration: 10
arena: {size: [4, 4, 4]}
communities:
  - {name: a, model: crazyflie2, count: 4, start: [3.7, 1, 1], goal: [1, 1, 1]}
