# expect: 7:51: drone 1 of community 'a' starts inside the obstacle at line 5
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: box, size: [1, 1, 1], position: [1.2, 1.2, 1], mass: 0}
communities:
  - {name: a, model: crazyflie2, count: 4, start: [1, 1, 1], goal: [3, 3, 3]}
