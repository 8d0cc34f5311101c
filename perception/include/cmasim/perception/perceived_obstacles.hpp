#pragma once
// From blobs to what the planner sees. A blob of area A (converted at its median depth) becomes
// an obstacle of radius sqrt(A / pi) + margin:
//   cylinder (default): a column from the floor (z = 0) up to the blob's top, Blob::p_W (the
//     centroid of its nearest surface back-projected at that surface's depth), centred on it in
//     x, y. An overhead sensor cannot see below a surface,
//     so the column is the honest, conservative reading.
//   sphere: centred sqrt(A / pi) behind that top point along the viewing ray.
#include <span>

#include "cmasim/perception/blob_detector.hpp"
#include "cmasim/perception/tracker.hpp"
#include "cmasim/planner/types.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim::perception {

// The detection (reference point, radius, top) of an obstacle blob seen from `eye_W`.
Detection to_detection(const Blob& blob, const Vec3& eye_W, PerceivedShape shape);

// A confirmed track as a planner obstacle at time t (position predicted along its velocity).
planner::ObstacleState to_planner_obstacle(const Track& track, double t, PerceivedShape shape,
                                           double margin);

}  // namespace cmasim::perception
