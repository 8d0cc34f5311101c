# expect: 6:15: lets its drones overlap
duration: 10
arena: {size: [4, 4, 4]}
communities:
  - {name: a, model: crazyflie2, count: 4, start: [1, 1, 1], goal: [3, 3, 3],
     spacing: 0.1}
