# expect: 5:41: expected an integer for 'count', got 2.5
duration: 10
arena: {size: [4, 4, 4]}
communities:
  - {name: a, model: crazyflie2, count: 2.5, start: [1, 1, 1], goal: [3, 3, 3]}
