#pragma once
// Geometry of drone spawns: the grid layout of a community, and the arena test. (Clearance
// from obstacles: signed_distance_W in cmasim/spec/shape_geometry.hpp.)
#include <vector>

#include "cmasim/spec/world_spec.hpp"

namespace cmasim::loader {

// Columns of a community's start grid: ceil(sqrt(count)).
int grid_columns(int count);
// Offset of member i from the community's `start` (xy plane, row-major) [m].
Vec3 grid_offset(int i, int count, double spacing);

// True if a sphere of `radius` about p lies inside the arena box.
bool inside_arena(const ArenaSpec& arena, const Vec3& p, double radius);

}  // namespace cmasim::loader
