# Two communities swap corners through a field of drifting boxes and cylinders: they meet in
# the middle, so separation, cohesion and obstacle avoidance all act at once. Beta keeps the
# world's CMA planner but flies faster (an override of the same type starts from the world's).
name: crossing
seed: 11
duration: 90
arena: {size: [20, 20, 6]}
obstacles:
  - {random: {count: 12, shape: box, size: [0.4, 0.9], speed: [0.2, 0.6], mass: [1, 4]}}
  - {random: {count: 8, shape: cylinder, radius: [0.2, 0.4], height: [0.6, 1.2],
              speed: [0.2, 0.5], region: [[5, 5, 0], [15, 15, 6]]}}
communities:
  - {name: alpha, model: crazyflie2, count: 9, start: [1.5, 1.5, 2], spacing: 0.5,
     goal: [17.5, 17.5, 3]}
  - name: beta
    model: crazyflie2
    count: 9
    start: [17.5, 1.5, 3]
    spacing: 0.5
    goal: [1.5, 17.5, 2]
    planner: {vmax: 1.5}
planner: {type: cma, rate: 48, vmax: 1.0, allowance: 0.5, weights: {goal: 1.5}}
record: {rate: 30}
