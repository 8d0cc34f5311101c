#pragma once
// Geometry of drone spawns: the grid layout of a community, and clearance from obstacles.
#include <vector>

#include "cmasim/spec/world_spec.hpp"

namespace cmasim::loader {

// Columns of a community's start grid: ceil(sqrt(count)).
int grid_columns(int count);
// Offset of member i from the community's `start` (xy plane, row-major) [m].
Vec3 grid_offset(int i, int count, double spacing);

// Distance from p_W to the obstacle's surface at its initial pose (negative inside) [m].
// A mesh is represented by its bounding box in its own frame (conservative).
double distance_to_obstacle(const ObstacleSpec& o, const std::vector<MeshData>& meshes,
                            const Vec3& p_W);

// True if a sphere of `radius` about p lies inside the arena box.
bool inside_arena(const ArenaSpec& arena, const Vec3& p, double radius);

}  // namespace cmasim::loader
