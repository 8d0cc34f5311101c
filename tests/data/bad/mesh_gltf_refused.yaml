# expect: 5:25: unsupported mesh format '.gltf'
duration: 1
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: mesh, file: meshes/model.gltf, position: [2, 2, 2], mass: 0}
