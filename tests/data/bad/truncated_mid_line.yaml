# expect: 8:1: unknown key 'obstac' in the world; did you mean 'obstacles'?
# worlds/default.yaml cut in the middle of a key (no newline at the end)
name: room
seed: 7
duration: 60
physics: {rate: 240, gravity: [0, 0, -9.81]}
arena: {size: [24, 18, 10]}
obstac