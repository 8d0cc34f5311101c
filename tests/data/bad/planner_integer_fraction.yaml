# expect: 4:36: expected an integer for 'planner.bezier_order', got 2.5
duration: 10
arena: {size: [4, 4, 4]}
planner: {type: cma, bezier_order: 2.5}
