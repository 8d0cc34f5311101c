# A drone commanded into a wall (issue 24): `crasher` flies at 2 m/s to a goal 7 cm from the
# x = 0 wall (its prop-guard sphere is 6.13 cm), brakes only in the last centimetre, reaches the
# goal at t = 1.25 s and then overshoots into the wall and bounces off it several times. The slow
# `bystander` keeps the run going until both have arrived (t = 3.8 s). So every drone reaches its
# goal with no obstacle or drone contact, and the run is clean only if drone-arena contacts are
# overlooked (tests/engine/run_output_test.cpp, tests/engine/flight_test.cpp, tests/cli).
name: wall-crash
seed: 1
duration: 8
arena: {size: [4, 3, 3]}
communities:
  - {name: crasher, model: crazyflie2, count: 1, start: [2, 1.5, 1.5], goal: [0.07, 1.5, 1.5],
     tolerance: 0.01, planner: {type: straight, rate: 48, vmax: 2, braking_distance: 0.01}}
  - {name: bystander, model: crazyflie2, count: 1, start: [3, 1, 1.5], goal: [3, 2.5, 1.5],
     planner: {type: straight, rate: 48, vmax: 0.5}}
record: {rate: 10}
