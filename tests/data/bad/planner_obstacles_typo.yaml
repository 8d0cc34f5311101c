# expect: 4:33: unknown value 'percieved' for 'planner.obstacles'; did you m
duration: 1
arena: {size: [4, 4, 4]}
planner: {type: cma, obstacles: percieved}
