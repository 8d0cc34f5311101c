# expect: 6:51: drone 1 of community 'b' starts overlapping drone 2 of community 'a'
duration: 10
arena: {size: [4, 4, 4]}
communities:
  - {name: a, model: crazyflie2, count: 2, start: [1, 1, 1], goal: [3, 3, 3]}
  - {name: b, model: crazyflie2, count: 1, start: [1.45, 1, 1], goal: [3, 2, 3]}
