# The stress issue's adversarial world: 50 spheres of radius 5 cm at 30 m/s in a 2 m box.
# At 240 Hz a sphere moves 12.5 cm per step, more than its diameter: only continuous
# collision detection keeps it inside. `cmasim stress --replay` checks every invariant.
name: adversarial_box
seed: 1
duration: 60
arena: {size: [2, 2, 2]}
obstacles:
  - {random: {count: 50, shape: sphere, radius: [0.05, 0.05], speed: [30, 30]}}
