# expect: 5:13: unknown shape 'sphear'; did you mean 'sphere'? (valid: sphere, box, cylinder, mesh)
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: sphear, radius: 0.5, position: [2, 2, 2]}
