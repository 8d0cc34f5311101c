# expect: 5:25: is a directory, not a file
duration: 1
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: mesh, file: meshes, position: [2, 2, 2], mass: 0}
