# expect: 1:1: the obstacles expanüﬂãê 150000
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {random: {count: 75000, radius: 0.001}}
  - {random: {count: 75000, riauds :0.001}}
