# The smallest useful world: one Crazyflie flies 2 m up and holds. A quick check of the
# controller and the physics, with no obstacles and the straight-line planner.
name: hover
duration: 10
arena: {size: [4, 4, 4]}
communities:
  - {name: solo, model: crazyflie2, count: 1, start: [2, 2, 0.5], goal: [2, 2, 2.5]}
planner: {type: straight, vmax: 0.5, braking_distance: 0.5}
