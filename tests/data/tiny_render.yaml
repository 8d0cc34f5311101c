# The small world of the command-line safety tests (tests/loader/cli_hostile_test.sh,
# writes_only_out_test.sh): one drone, one moving sphere, tiny frames, 0.3 s.
name: tiny
duration: 0.3
arena: {size: [4, 4, 3]}
obstacles:
  - {shape: sphere, radius: 0.2, position: [2, 2, 1.5], velocity: [0.5, 0, 0]}
communities:
  - {name: a, model: crazyflie2, count: 1, start: [1, 1, 1], goal: [3, 3, 1]}
render: {width: 64, height: 48, fps: 10}
