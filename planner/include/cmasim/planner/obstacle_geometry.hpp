#pragma once
// Exact point queries against an obstacle's shape, optionally scaled about its centre (a field
// region is the shape scaled by the field weight). In planar mode the query point is moved to the
// obstacle centre's height, so every shape is its horizontal cross-section through the centre.
#include "cmasim/planner/types.hpp"

namespace cmasim::planner {

// The point of the shape (scaled by `scale`, solid) nearest to p_W; p_W itself when inside [m].
Vec3 closest_point_on_shape(const ObstacleState& obstacle, const Vec3& p_W, double scale,
                            bool planar);

// Distance from p_W to the scaled solid shape; 0 inside [m].
double distance_to_shape(const ObstacleState& obstacle, const Vec3& p_W, double scale, bool planar);

// The smallest scale s >= 0 for which p_W lies in the shape scaled by s (the shape's "gauge"
// of p_W about its centre). A region of scale W contains p_W exactly when gauge <= W.
double shape_gauge(const ObstacleState& obstacle, const Vec3& p_W, bool planar);

// Drops z when planar.
inline Vec3 flatten(const Vec3& v, bool planar) {
  return planar ? Vec3(v.x(), v.y(), 0.0) : v;
}

}  // namespace cmasim::planner
