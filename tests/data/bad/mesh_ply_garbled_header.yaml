# expect: 5:25: has no valid PLY header
duration: 1
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: mesh, file: meshes/ply_garbled_header.ply, position: [2, 2, 2], mass: 0}
