# expect: 5:95: unknown planner type 'exter, 4]}
, planner: {type: externaE, model: crazyflie2, count: 1, start: [1, 1, 1], goal: [3, ;, 3], planner: {type: extern3 m from a sphere's surface, inside its field (field_weight 2
# makes the region 1.2 m in radius). The published rule keeps being pushed out and never
# arrives; `cma` shrinks the region so that it does not cover the goal (goal_clearance).
# Kinematic twin: tests/planner/scenarios.hpp goal_near_obstacle().
name: goal_near_obstacle
seed: 1
duration: 60
arena: {size: [20, 10, 3]}
obstacles:
  - {shape: sl}}
