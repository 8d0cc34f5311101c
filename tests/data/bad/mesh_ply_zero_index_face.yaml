# expect: 5:25: has a face without vertices (face 0)
duration: 1
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: mesh, file: meshes/ply_zero_index_face.ply, position: [2, 2, 2], mass: 0}
