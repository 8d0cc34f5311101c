#pragma once
// Exact Euclidean shortest path among convex polygonal obstacles inside a rectangular field, by
// the (reduced) visibility graph: a shortest path bends only at obstacle vertices, and only on
// lines tangent to the obstacle there. With obstacles grown by grow_square() this is the true
// optimum up to the stated growth tolerance, and never shorter than it.
#include <span>
#include <vector>

#include "cmasim/planner/grid2d/geometry.hpp"

namespace cmasim::planner::grid2d {

struct VisibilityPath {
  bool found = false;
  double length = 0.0;
  std::vector<Vec2> points_F;  // start, bend vertices, goal
};

// Paths may touch obstacle boundaries but not enter their interiors, and stay inside the
// closed field [field_lo, field_hi] (which is convex, so only the bend points are checked).
VisibilityPath visibility_shortest_path(std::span<const ConvexPolygon> obstacles,
                                        const Vec2& start_F, const Vec2& goal_F,
                                        const Vec2& field_lo_F, const Vec2& field_hi_F);

}  // namespace cmasim::planner::grid2d
