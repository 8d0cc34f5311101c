# expect: 6:33: 'planner.vmax' must be in (0, 100] m/s, got 0
duration: 10
arena: {size: [4, 4, 4]}
communities:
  - {name: a, model: crazyflie2, count: 1, start: [1, 1, 1], goal: [3, 3, 3],
     planner: {type: cma, vmax: 0}}
