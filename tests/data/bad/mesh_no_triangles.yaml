# expect: 5:25: no_faces.obj
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: mesh, file: no_faces.obj, position: [2, 2, 2]}
