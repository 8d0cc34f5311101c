# expect: 5:41: 'count' must be in [0, 100000], got -1
duration: 10
arena: {size: [4, 4, 4]}
communities:
  - {name: a, model: crazyflie2, count: -1, start: [1, 1, 1], goal: [3, 3, 3]}
