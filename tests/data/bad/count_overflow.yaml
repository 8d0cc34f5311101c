# expect: 5:22: 'count' must be in [0, 100000], got 99999999999999999999999
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {random: {count: 99999999999999999999999, shape: sphere, radius: 0.1}}
communities:
  - {name: a, model: crazyflie2, count: 1e400, start: [1, 1, 1], goal: [3, 3, 3]}
