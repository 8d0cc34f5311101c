# expect: 5:32: unknown shape 'mesh'
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {random: {count: 3, shape: mesh}}
