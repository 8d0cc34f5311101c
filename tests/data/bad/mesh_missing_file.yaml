# expect: 5:25: not found
duration: 10
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: mesh, file: no_such_mesh.obj, position: [2, 2, 2]}
