# A warehouse (the paper's application: "warehouse and inventory automation"): a 30 x 20 x 5 m
# hall with three rows of full-height shelves (9 x 1 x 5 m, mass 0) on either side of a 4 m cross
# aisle, and four carts (40 kg boxes, 1.6 m tall, floating just above the floor) moving along
# the aisles at 0.3-0.8 m/s and bouncing off the hall's walls. Two communities cross the hall
# corner to corner, from the south aisle to the north one, through the aisles and the cross
# aisle. `cma` follows the geodesic through the shelves (guidance: geodesic) and dodges the carts
# and each other reactively.
name: warehouse
seed: 1
duration: 120
arena: {size: [30, 20, 5]}
obstacles:
  # Shelf rows at y = 5, 10, 15, each split by the cross aisle x in [13, 17].
  - {shape: box, size: [9, 1, 5], position: [8.5, 5, 2.5], mass: 0}
  - {shape: box, size: [9, 1, 5], position: [21.5, 5, 2.5], mass: 0}
  - {shape: box, size: [9, 1, 5], position: [8.5, 10, 2.5], mass: 0}
  - {shape: box, size: [9, 1, 5], position: [21.5, 10, 2.5], mass: 0}
  - {shape: box, size: [9, 1, 5], position: [8.5, 15, 2.5], mass: 0}
  - {shape: box, size: [9, 1, 5], position: [21.5, 15, 2.5], mass: 0}
  # Carts: two along the middle aisles (x), one along the cross aisle (y), one in the north aisle.
  - {shape: box, size: [1.2, 0.8, 1.6], position: [8, 7.5, 1.0], velocity: [0.5, 0, 0], mass: 40}
  - {shape: box, size: [1.2, 0.8, 1.6], position: [22, 12.5, 1.0], velocity: [-0.6, 0, 0], mass: 40}
  - {shape: box, size: [0.8, 1.2, 1.6], position: [15, 8, 1.0], velocity: [0, 0.4, 0], mass: 40}
  - {shape: box, size: [1.2, 0.8, 1.6], position: [20, 17.5, 1.0], velocity: [-0.8, 0, 0], mass: 40}
communities:
  - {name: alpha, model: crazyflie2, count: 3, start: [2, 2, 1.5], spacing: 0.6,
     goal: [27.5, 18, 1.5], tolerance: 0.25}
  - {name: beta, model: crazyflie2, count: 3, start: [27.5, 2, 1.5], spacing: 0.6,
     goal: [2, 18, 1.5], tolerance: 0.25}
planner: {type: cma, rate: 48, vmax: 1.0}
