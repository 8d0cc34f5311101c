worlds: [tiny.yaml]
grid:
  planner.vmax: [&a [1, *a]]
seeds: [1]
