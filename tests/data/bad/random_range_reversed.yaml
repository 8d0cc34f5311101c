# expect: 5:48: range 'radius' has lo > hi
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {random: {count: 3, shape: sphere, radius: [0.5, 0.2]}}
