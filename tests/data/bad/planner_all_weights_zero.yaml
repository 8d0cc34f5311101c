# expect: 4:10: invalid cma planner: planner.weights: at least one weight must be positive
duration: 10
arena: {size: [4, 4, 4]}
planner: {type: cma, weights: {separation: 0, alignment: 0, cohesion: 0, goal: 0, obstacle: 0}}
