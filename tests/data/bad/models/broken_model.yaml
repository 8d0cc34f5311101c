# A model with several mistakes: used by community_bad_model_file.yaml.
name: broken
mass: -0.5
inertia: [1e-5, 1e-5, 2e-5]
arm_length: 0.04
rotors:
  - {position: [0.03, 0, 0], spin: 0}
  - {position: [-0.03, 0, 0], spin: 1}
kf: 3e-10
km: 8e-12
max_rpm: 20000
collision: {shape: cylinder, radius: 0.05, height: 0.02}
