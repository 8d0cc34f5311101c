# A test model with every key; its render mesh resolves relative to this file.
name: tiny
mass: 0.5
inertia: [0.002, 0.002, 0.003]
arm_length: 0.1
rotors:
  - {position: [0.0707, -0.0707, 0], spin: -1}
  - {position: [-0.0707, -0.0707, 0], spin: 1}
  - {position: [-0.0707, 0.0707, 0], spin: -1}
  - {position: [0.0707, 0.0707, 0], spin: 1}
kf: 1.0e-7
km: 1.6e-9
max_rpm: 10000
motor_tau: 0.025
drag: [0.01, 0.01, 0.02]
collision: {shape: box, size: [0.3, 0.4, 0.12], restitution: 0.25, friction: 0.75}
mesh: {file: tetra.obj, scale: 0.1}
controller:
  kp_velocity_xy: 3.0
  kp_velocity_z: 4.0
  ki_velocity: 0.2
  max_tilt_deg: 25
  max_accel: 4.0
  kp_attitude: [9, 9, 4]
  kp_rate: [35, 35, 18]
  max_rate: 7.0
