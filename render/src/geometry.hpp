#pragma once
// Triangle meshes for the GPU: interleaved position + normal (6 floats a vertex) and indices.
#include <cstdint>
#include <vector>

#include "cmasim/spec/world_spec.hpp"

namespace cmasim::render {

struct GpuMesh {
  std::vector<float> vertices;  // x y z nx ny nz
  std::vector<std::uint32_t> indices;
};

GpuMesh unit_sphere(int slices, int stacks);  // radius 1
GpuMesh unit_cube();                          // side 1, centred
GpuMesh unit_cylinder(int slices);            // radius 1, z in [-0.5, 0.5]
// Flat-shaded (one normal a face) up to kFlatShadingLimit triangles, smooth above that to
// keep memory in check. Indices out of range are dropped.
GpuMesh from_mesh_data(const MeshData& mesh);
inline constexpr std::size_t kFlatShadingLimit = 200000;

}  // namespace cmasim::render
