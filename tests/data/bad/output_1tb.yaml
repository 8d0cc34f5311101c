# expect: 7:9: the run would write at least 931 GB
# 100 drones recorded at 240 Hz for 2e5 s (55 h): trajectory.csv alone would be ~1 TB.
duration: 2e5
arena: {size: [10, 10, 5]}
communities:
  - {name: a, model: crazyflie2, count: 100, start: [1, 1, 1], spacing: 0.5, goal: [5, 5, 3]}
record: {rate: 240}
