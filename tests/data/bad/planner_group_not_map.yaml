# expect: 4:31: expected a map for 'planner.weights', got '2'
duration: 10
arena: {size: [4, 4, 4]}
planner: {type: cma, weights: 2}
