#pragma once
// Triangle meshes into the z-buffer, both sides (the renderer does not cull meshes).
#include <Eigen/Geometry>

#include "cast_frame.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim::perception::detail {

// Draws `mesh` at pose T_CB. scratch_C must hold mesh.vertices.size() points (its vertices in C
// are written there). Triangles with an index out of range are skipped, as the renderer does.
void raster_mesh(const CastFrame& f, const MeshData& mesh, const Eigen::Isometry3d& T_CB,
                 Eigen::Vector3d* scratch_C);

}  // namespace cmasim::perception::detail
