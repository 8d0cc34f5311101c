# Failure mode: cohesion pulling against the goal. Four drones in a wide 2 x 2 formation (3 m
# apart; each goal keeps its start offset) with cohesion weighted twice the goal: near its goal
# every member is pulled toward the others harder than toward its goal, so the published rule
# never settles (and the members collide in the middle). `cma` drops the part of alignment and
# cohesion that points against the goal (goal_priority).
# Kinematic twin: tests/planner/scenarios.hpp cohesion_vs_goal().
name: cohesion_vs_goal
seed: 1
duration: 90
arena: {size: [20, 10, 3]}
communities:
  - {name: alpha, model: crazyflie2, count: 4, start: [3, 3.5, 1.5], spacing: 3.0,
     goal: [15, 3.5, 1.5], tolerance: 0.25, formation: grid}
planner: {type: cma, rate: 48, vmax: 1.0, weights: {cohesion: 2.0, goal: 1.0}}
