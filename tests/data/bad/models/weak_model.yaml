# A model whose rotors cannot lift it (max thrust 4 kf max_rpm^2 = 0.0126 N < m g = 0.265 N).
mass: 0.027
inertia: [1.4e-5, 1.4e-5, 2.17e-5]
arm_length: 0.04
rotors:
  - {position: [0.028, -0.028, 0], spin: -1}
  - {position: [-0.028, -0.028, 0], spin: 1}
  - {position: [-0.028, 0.028, 0], spin: -1}
  - {position: [0.028, 0.028, 0], spin: 1}
kf: 3.16e-10
km: 7.94e-12
max_rpm: 3000
collision: {shape: sphere, radius: 0.06}
