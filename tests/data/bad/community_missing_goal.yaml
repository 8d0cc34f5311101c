# expect: 5:5: missing required key 'goal' in a community
duration: 10
arena: {size: [4, 4, 4]}
communities:
  - {name: a, model: crazyflie2, count: 2, start: [1, 1, 1]}
