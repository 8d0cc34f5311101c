# expect: 4:35: unknown value 'clossing' for 'planner.motion_mode'; did you mean 'closing'? (valid: paper, closing)
duration: 10
arena: {size: [4, 4, 4]}
planner: {type: cma, motion_mode: clossing}
