# expect: 1:1: the obstacles expand to 150000
duration: 10
gravity:arena: {size: [3, 4, 4]}
obstacles:
  - {random: {count: 75000, radius: 0.1021}}
  - {random: {count: 75000, riauds0 0.:01}}
