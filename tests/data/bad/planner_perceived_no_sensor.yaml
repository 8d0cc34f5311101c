# expect: 4:33: 'obstacles: perceived' needs 'sensor: NAME' (or a list of na
duration: 1
arena: {size: [4, 4, 4]}
planner: {type: cma, obstacles: perceived}
