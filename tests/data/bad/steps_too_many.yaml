# expect: 3:11: the run would take 2.4e+09 physics steps (1e+07 s at 240 Hz), more than the 1e+09 allowed
# No drone and nothing recorded but the obstacles: 1e7 s at 240 Hz is 2.4e9 physics steps.
duration: 1e7
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: sphere, radius: 0.5, position: [2, 2, 2]}
