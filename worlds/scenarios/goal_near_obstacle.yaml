# Failure mode: the goal lies 0.3 m from a sphere's surface, inside its field (field_weight 2
# makes the region 1.2 m in radius). The published rule keeps being pushed out and never
# arrives; `cma` shrinks the region so that it does not cover the goal (goal_clearance).
# Kinematic twin: tests/planner/scenarios.hpp goal_near_obstacle().
name: goal_near_obstacle
seed: 1
duration: 60
arena: {size: [20, 10, 3]}
obstacles:
  - {shape: sphere, radius: 0.6, position: [15, 5, 1.5], mass: 0}
communities:
  - {name: alpha, model: crazyflie2, count: 1, start: [3, 5.2, 1.5], goal: [15.9, 5, 1.5], tolerance: 0.25}
planner: {type: cma, rate: 48, vmax: 1.0, field_weight: 2.0}
