# expect: 4:11: the run would write at least 74.1 TB
# 1e5 random obstacles recorded at 60 Hz for a day: ~74 TB of obstacles.csv, refused before
# a single obstacle is placed.
duration: 86400
arena: {size: [100, 100, 100]}
obstacles:
  - {random: {count: 100000, shape: sphere, radius: [0.05, 0.1], speed: [0, 1]}}
