# expect: 4:10: the planner rate 500 Hz exceeds the physics rate 240 Hz
duration: 10
arena: {size: [4, 4, 4]}
planner: {rate: 500}
