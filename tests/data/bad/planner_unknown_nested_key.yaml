# expect: 4:32: unknown planner key 'weights.gaol'; did you mean 'weights.goal'?
duration: 10
arena: {size: [4, 4, 4]}
planner: {type: cma, weights: {gaol: 2}}
