# sweeps/example.yaml
worlds: [../worlds/dynamic_field.yaml]      # one file or a list; relative to this file
grid:                                       # the product of all lists (the last varies fastest)
  planner.type: [cma, cma-paper]
  planner.vmax: [0.5, 1]
  communities.0.count: [5, 10]
points:                                     # optional: extra cells, each a map of key: value
  - {planner.type: straight, planner.vmax: 1}
seeds: {from: 1, to: 5}                     # or a list: [1, 2, 3, 17]
metrics: [success, time_to_goal, path_ratio, contacts]
