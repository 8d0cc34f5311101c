# expect: 10:*: YAML syntax error: end of sequence flow not found
# worlds/default.yaml cut in the middle of a flow sequence (no newline at the end)
name: room
seed: 7
duration: 60
physics: {rate: 240, gravity: [0, 0, -9.81]}
arena: {size: [24, 18, 10]}
obstacles:
  - {shape: box, size: [1, 1, 2], position: [12, 9, 5], velocity: [0.4, -0.3, 0.2]}
  - {shape: cylinder, radius: 0.4, height: 1.5, position: [7,