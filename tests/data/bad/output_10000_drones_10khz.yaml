# expect: 8:9: the run would write at least 19.8 PB
# 10 000 drones recorded at the physics rate, 10 kHz, for 1e6 s: ~3e16 bytes and 1e10 steps.
duration: 1e6
physics: {rate: 10000}
arena: {size: [60, 60, 10]}
communities:
  - {name: swarm, model: crazyflie2, count: 10000, start: [5, 5, 1], spacing: 0.5, goal: [5, 5, 8]}
record: {rate: 10000}
