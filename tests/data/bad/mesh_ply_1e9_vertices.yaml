# expect: 5:25: declares 1000000000 vertices, more than the 6000000 allowed
duration: 1
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: mesh, file: meshes/ply_1e9_vertices.ply, position: [2, 2, 2], mass: 0}
