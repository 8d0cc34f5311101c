# expect: 5:46: 'scale' must be > 0, got -2
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: mesh, file: no_faces.obj, scale: -2, position: [2, 2, 2]}
