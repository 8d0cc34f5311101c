#pragma once
// An obstacle's derived geometry, computed once when the world is loaded (as MuJoCo's compiler
// fills geom_rbound), and the one signed-distance function for every shape. Nothing else in
// the program switches on a shape to find a radius, an extent or a distance.
#include <vector>

#include "cmasim/planner/types.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim {

// The geometry of `o`'s shape (its mesh from `meshes` for ShapeKind::Mesh; a mesh index that is
// out of range gives all zeros). The loader stores it in ObstacleSpec::geometry; code that
// builds an ObstacleSpec by hand calls this too.
ShapeGeometry derive_shape_geometry(const ObstacleSpec& o, const std::vector<MeshData>& meshes);

// Signed distance [m] from p_O, a point in the obstacle's frame O, to the shape's surface:
// negative inside. Exact for spheres, boxes and cylinders. A mesh is the intersection of its
// vertices' bounding box and bounding sphere, so for a mesh this is a lower bound of the
// distance to its triangles (never more clearance than there is).
double signed_distance_O(const ObstacleSpec& o, const Vec3& p_O);

// The same from a point in the world for an obstacle at pose (p_WO, q_WO).
inline double signed_distance_W(const ObstacleSpec& o, const Vec3& p_WO, const Quat& q_WO,
                                const Vec3& p_W) {
  return signed_distance_O(o, q_WO.conjugate() * (p_W - p_WO));
}

// Half extents [m] along the world axes of a box about p_WO that contains the obstacle at
// orientation q_WO: exact for spheres, boxes and cylinders' boxes; a mesh's bounding sphere.
Vec3 world_half_extents(const ObstacleSpec& o, const Quat& q_WO);

// How the planner sees the shape: a mesh is the box geometry.half_extents_O about its origin.
planner::ObstacleShape planner_shape(ShapeKind shape);

}  // namespace cmasim
