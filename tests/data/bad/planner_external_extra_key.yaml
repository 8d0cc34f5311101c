# expect: 4:36: 'planner.braking_distance' does not apply to an external planner
duration: 10
arena: {size: [4, 4, 4]}
planner: {type: external, vmax: 1, braking_distance: 2}
