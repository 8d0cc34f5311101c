# The README's planner comparison: every planner type on the same seeded dynamic field
# (10 drones, 40 floating spheres at up to 2x vmax), seeds 1-20, full physics.
# Regenerate the README table with: tools/planner-table.sh
worlds: [../worlds/dynamic_field.yaml]
grid:
  planner.type: [cma, cma-paper, astar-intervals, straight]
seeds: {from: 1, to: 20}
metrics: [time_to_goal, path_ratio, min_separation, min_clearance]
