# Failure mode: a serpentine of three full-height shelves (1 x 16 x 5 m) whose gaps alternate
# between the two ends of a 30 x 20 x 5 m hall: the straight line to the goal crosses all three,
# so a purely reactive goal term stalls at the first shelf, and boundary following may round the
# second one the long way. `cma` follows the geodesic (guidance: geodesic); cma-paper stalls.
name: serpentine
seed: 1
duration: 150
arena: {size: [30, 20, 5]}
obstacles:
  - {shape: box, size: [1, 16, 5], position: [7.5, 8, 2.5], mass: 0}
  - {shape: box, size: [1, 16, 5], position: [15, 12, 2.5], mass: 0}
  - {shape: box, size: [1, 16, 5], position: [22.5, 8, 2.5], mass: 0}
communities:
  - {name: alpha, model: crazyflie2, count: 6, start: [2, 2, 1.5], spacing: 0.6,
     goal: [27, 17, 1.5], tolerance: 0.25}
planner: {type: cma, rate: 48, vmax: 1.0}
