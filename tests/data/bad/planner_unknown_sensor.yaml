# expect: 5:52: unknown sensor 'ceilng'; did you mean 'ceiling'? (sensors: c
duration: 1
arena: {size: [4, 4, 4]}
sensors: [{name: ceiling, position: [2, 2, 3], look_at: [2, 2, 0]}]
planner: {type: cma, obstacles: perceived, sensor: ceilng}
