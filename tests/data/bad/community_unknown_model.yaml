# expect: 5:22: unknown model 'crazyflie3'; did you mean 'crazyflie2'? (shipped models: crazyflie2, quad1kg
duration: 10
arena: {size: [4, 4, 4]}
communities:
  - {name: a, model: crazyflie3, count: 2, start: [1, 1, 1], goal: [3, 3, 3]}
