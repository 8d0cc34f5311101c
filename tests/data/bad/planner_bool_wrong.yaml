# expect: 4:35: expected true or false for 'planner.real_bodies', got '3'
duration: 10
arena: {size: [4, 4, 4]}
planner: {type: cma, real_bodies: 3}
