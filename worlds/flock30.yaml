# A flock: 30 crazyflie2 cross a 40 x 40 x 10 m hall diagonally, keeping their grid formation,
# past four static pillars that stand in the flock's way. The flocking figures in summary.json
# (communities[].order: phi_corr, phi_vel, phi_coll, after Vasarhelyi et al. 2018) are the ones
# to read here; tests/engine/flight_test.cpp asserts phi_corr >= 0.95, phi_vel >= 0.85, no
# drone-drone contact and a minimum separation of at least half the allowance.
name: flock30
seed: 1
duration: 150
arena: {size: [40, 40, 10]}
obstacles:
  - {shape: cylinder, radius: 0.4, height: 10, position: [12, 13, 5], mass: 0}
  - {shape: cylinder, radius: 0.4, height: 10, position: [19, 21, 5], mass: 0}
  - {shape: cylinder, radius: 0.4, height: 10, position: [24, 23, 5], mass: 0}
  - {shape: cylinder, radius: 0.4, height: 10, position: [28, 30, 5], mass: 0}
communities:
  - {name: flock, model: crazyflie2, count: 30, start: [3, 3, 4], spacing: 0.8,
     goal: [33, 33, 6], tolerance: 0.3}
planner: {type: cma, rate: 48, vmax: 1.0}
record: {rate: 30}
