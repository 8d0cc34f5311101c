# expect: 5:25: declares 2100000 triangles, more than the 2000000 allowed
duration: 1
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: mesh, file: meshes/stl_2m_claimed.stl, position: [2, 2, 2], mass: 0}
