# expect: 6:12: duplicate community name 'a'
duration: 10
arena: {size: [4, 4, 4]}
communities:
  - {name: a, model: crazyflie2, count: 1, start: [1, 1, 1], goal: [3, 3, 3]}
  - {name: a, model: crazyflie2, count: 1, start: [2, 1, 1], goal: [3, 2, 3]}
