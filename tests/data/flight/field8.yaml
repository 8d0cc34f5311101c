# The second, untuned dynamic field of the flight campaign (tests/engine/flight_campaign_test.cpp):
# another drone count, arena and obstacle size than worlds/dynamic_field.yaml. 8 drones cross a
# 30 x 20 x 8 m room through 30 spheres of 0.4-0.8 m moving at 0.5-2 m/s (up to 2x vmax).
name: field8
seed: 1
duration: 100
arena: {size: [30, 20, 8]}
obstacles:
  - {random: {count: 30, shape: sphere, radius: [0.4, 0.8], speed: [0.5, 2.0],
              region: [[5, 0, 0], [25, 20, 8]]}}
communities:
  - {name: flock, model: crazyflie2, count: 8, start: [1.5, 2.0, 3], spacing: 0.7,
     goal: [27.0, 16.0, 5], tolerance: 0.3}
planner: {type: cma, rate: 48, vmax: 1.0}
record: {rate: 30}
