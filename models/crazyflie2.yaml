# Bitcraze Crazyflie 2.x nano quadrotor, "X" configuration.
# Constants from J. Förster, "System Identification of the Crazyflie 2.0 Nano Quadrocopter",
# BSc thesis, ETH Zurich, 2015, as also used by gym-pybullet-drones (cf2x.urdf):
#   m = 0.027 kg, arm = 0.0397 m, Ixx = Iyy = 1.4e-5, Izz = 2.17e-5 kg m^2,
#   kf = 3.16e-10 N/rpm^2, km = 7.94e-12 N m/rpm^2, thrust-to-weight ratio 2.25.
# max_rpm follows from the thrust-to-weight ratio: sqrt(2.25 m g / (4 kf)) = 21714 rpm.
# Motor time constant and linear drag are engineering estimates, not from the thesis.
name: crazyflie2
mass: 0.027                 # kg
inertia: [1.4e-5, 1.4e-5, 2.17e-5]   # kg m^2, principal, body axes
arm_length: 0.0397          # m, hub distance from the centre
# Rotor hubs in body axes (x forward, y left, z up). spin +1 = counter-clockwise seen from
# above, whose reaction torque on the body is -z. Crazyflie: M1 front-right CW, M2 back-right
# CCW, M3 back-left CW, M4 front-left CCW.
rotors:
  - {position: [0.028072, -0.028072, 0], spin: -1}
  - {position: [-0.028072, -0.028072, 0], spin: 1}
  - {position: [-0.028072, 0.028072, 0], spin: -1}
  - {position: [0.028072, 0.028072, 0], spin: 1}
kf: 3.16e-10                # N/rpm^2
km: 7.94e-12                # N m/rpm^2
max_rpm: 21714              # rpm
motor_tau: 0.015            # s, first-order lag of rotor speed
drag: [0.002, 0.002, 0.003] # N s/m, linear, body axes
# Collision: the sphere enclosing the 6 cm propeller circle and the 2.5 cm body height,
# hypot(0.06, 0.0125) m (a prop guard). A sphere is the one shape whose contacts Bullet resolves
# exactly against every other shape; a thin box or cylinder was overrun by obstacles moving more
# than its 1.25 cm half-height per step and stayed stuck inside them (docs/stress.md).
collision: {shape: sphere, radius: 0.0613}  # m
mesh: {file: meshes/quadrotor.obj, scale: 0.06}              # render only
controller:
  kp_velocity_xy: 4.0       # 1/s
  kp_velocity_z: 5.0        # 1/s
  ki_velocity: 0.5          # 1/s^2
  max_tilt_deg: 30          # deg
  max_accel: 5.0            # m/s^2
  kp_attitude: [10, 10, 5]  # 1/s
  kp_rate: [40, 40, 20]     # 1/s
  max_rate: 8.0             # rad/s
