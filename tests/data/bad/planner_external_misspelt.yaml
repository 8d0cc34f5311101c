# expect: 5:95: unknown planner type 'externl'; did you mean 'external'?
duration: 10
arena: {size: [4, 4, 4]}
communities:
  - {name: a, model: crazyflie2, count: 1, start: [1, 1, 1], goal: [3, 3, 3], planner: {type: externl}}
