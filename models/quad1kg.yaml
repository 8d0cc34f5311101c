# A generic 1 kg quadrotor with 0.25 m arms (450 mm class, 10" propellers), "X" configuration.
# Inertia from a uniform-mass estimate of a 450 mm frame with 4 motors of 55 g at the arm ends
# and a 0.45 kg centre body. kf is chosen so that hover is at 5000 rpm (m g / 4 = kf 5000^2);
# km/kf = 0.016 m is typical of 10" propellers; max_rpm gives a thrust-to-weight ratio of 2.25.
name: quad1kg
mass: 1.0
inertia: [0.0123, 0.0123, 0.0224]
arm_length: 0.25
rotors:
  - {position: [0.176777, -0.176777, 0], spin: -1}
  - {position: [-0.176777, -0.176777, 0], spin: 1}
  - {position: [-0.176777, 0.176777, 0], spin: -1}
  - {position: [0.176777, 0.176777, 0], spin: 1}
kf: 9.81e-8                 # N/rpm^2
km: 1.5696e-9               # N m/rpm^2
max_rpm: 7500               # rpm
motor_tau: 0.03             # s
drag: [0.05, 0.05, 0.08]    # N s/m
# Collision: the sphere enclosing the 0.37 m propeller circle and the 0.1 m body height,
# hypot(0.37, 0.05) m, as for crazyflie2 (see there).
collision: {shape: sphere, radius: 0.3734}  # m
mesh: {file: meshes/quadrotor.obj, scale: 0.37}
controller:
  kp_velocity_xy: 4.0
  kp_velocity_z: 5.0
  ki_velocity: 0.5
  max_tilt_deg: 30
  max_accel: 5.0
  kp_attitude: [8, 8, 4]
  kp_rate: [30, 30, 15]
  max_rate: 6.0
