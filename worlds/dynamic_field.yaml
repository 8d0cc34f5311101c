# A dynamic field: 10 drones cross a room through 40 floating spheres that move at up to twice
# the drones' speed limit and bounce off each other and the walls. The planner comparison in
# the README runs this world over seeds 1..20 with each planner type
# (sweeps/planners.yaml; tools/planner-table.sh regenerates the table).
name: dynamic_field
seed: 1
duration: 90
arena: {size: [24, 18, 10]}
obstacles:
  - {random: {count: 40, shape: sphere, radius: [0.3, 0.6], speed: [0.5, 2.0],
              region: [[4, 0, 0], [20, 18, 10]]}}
communities:
  - {name: flock, model: crazyflie2, count: 10, start: [1.5, 1.5, 4], spacing: 0.6,
     goal: [21.0, 15.0, 6], tolerance: 0.3}
planner: {type: cma, rate: 48, vmax: 1.0}
record: {rate: 30}
