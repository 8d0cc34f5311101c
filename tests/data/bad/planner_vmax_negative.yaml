# expect: 4:28: 'planner.vmax' must be in (0, 100] m/s, got -1
duration: 10
arena: {size: [4, 4, 4]}
planner: {type: cma, vmax: -1}
