# make bench: loading and checking a sweep spec of 10^6 cells (six keys of ten values each, one
# seed), the most one spec may hold. tools/bench-sweep.sh times `cmasim sweep` up to the point
# where it would start the runs; target: <= 10 s and <= 500 MB (docs/sweep.md).
worlds: [short_world.yaml]
grid:
  communities.0.count: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  duration: [21, 22, 23, 24, 25, 26, 27, 28, 29, 30]
  record.rate: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  obstacles.0.random.count: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  planner.rate: [11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
  planner.vmax: [0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4]
seeds: [1]
