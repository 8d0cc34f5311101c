# expect: 5:22: 'sensor' applies only with 'obstacles: perceived'
duration: 1
arena: {size: [4, 4, 4]}
sensors: [{name: ceiling, position: [2, 2, 3], look_at: [2, 2, 0]}]
planner: {type: cma, sensor: ceiling}
