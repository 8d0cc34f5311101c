# The seed paper's future work, in 3D: drones cross a low room through floating balls that only
# two ceiling Kinect V1 sensors see. The planner plans on the perceived balls (columns of
# radius sqrt(A / pi) + margin from the depth-slice blobs, tracked for their velocities); the
# physics uses the true ones. docs/perception.md; `tools/perceived-room.sh` compares 20 seeds
# against the same world planned on the truth.
#
# Coverage: each sensor at 3.3 m sees 2.33 x 1.75 m at the ball tops (2.1 m away); side by
# side at x = 1.5 and 3.9 m they see x in [0.33, 5.07] m of the 5.4 m room at that height.
name: perceived_room
seed: 1
duration: 40
physics: {rate: 240, gravity: [0, 0, -9.81]}
arena: {size: [5.4, 1.8, 3.4]}
sensors:
  - {name: ceiling_a, type: kinect_v1, position: [1.5, 0.9, 3.3], look_at: [1.5, 0.9, 0],
     rate: 30, noise: realistic, shadows: true, obstacle_slice: [1.9, 2.25]}
  - {name: ceiling_b, type: kinect_v1, position: [3.9, 0.9, 3.3], look_at: [3.9, 0.9, 0],
     rate: 30, noise: realistic, shadows: true, obstacle_slice: [1.9, 2.25]}
obstacles:
  # Balls of 0.35-0.45 m floating across the drones' height (0.8 m), bouncing elastically off
  # each other and the walls; their tops are about 2.1 m below the sensors.
  - {shape: sphere, radius: 0.20, position: [1.4, 0.5, 1.0], velocity: [0.2, 0.25, 0]}
  - {shape: sphere, radius: 0.22, position: [2.4, 1.3, 0.98], velocity: [-0.15, -0.3, 0]}
  - {shape: sphere, radius: 0.18, position: [3.2, 0.6, 1.02], velocity: [0.1, 0.3, 0]}
  - {shape: sphere, radius: 0.20, position: [4.1, 1.2, 1.0], velocity: [-0.25, -0.2, 0]}
communities:
  - {name: alpha, model: crazyflie2, count: 2, start: [0.35, 0.6, 0.8], spacing: 0.4,
     goal: [4.6, 0.6, 0.8], tolerance: 0.2}
planner: {type: cma, rate: 48, vmax: 0.5, allowance: 0.3, obstacles: perceived,
          sensor: [ceiling_a, ceiling_b], perceived_margin: 0.05}
record: {rate: 30}
