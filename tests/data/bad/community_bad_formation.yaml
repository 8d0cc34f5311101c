# expect: 6:17: unknown formation 'gird'; did you mean 'grid'?
duration: 10
arena: {size: [4, 4, 4]}
communities:
  - {name: a, model: crazyflie2, count: 1, start: [1, 1, 1], goal: [3, 3, 3],
     formation: gird}
