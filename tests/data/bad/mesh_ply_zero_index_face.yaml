# expect: 5:25: face 0 has no vertices
duration: 1
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: mesh, file: meshes/ply_zero_index_face.ply, position: [2, 2, 2], mass: 0}
