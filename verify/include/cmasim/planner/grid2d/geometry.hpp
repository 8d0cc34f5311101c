#pragma once
// Plane geometry for the static 2D planners: axis-aligned square obstacles, their growth by a
// clearance radius into convex polygons, and the segment tests the planners share.
// Units are those of the field (the verification uses cm); frame F is the field's, origin at
// its lower-left corner, x right, y up.
#include <Eigen/Core>
#include <vector>

namespace cmasim::planner::grid2d {

using Vec2 = Eigen::Vector2d;

// An axis-aligned square obstacle.
struct Square {
  Vec2 center_F = Vec2::Zero();
  double half = 0.0;  // half the side length
};

// A convex polygon, vertices counter-clockwise, no repeated vertex.
struct ConvexPolygon {
  std::vector<Vec2> vertices_F;
};

// How far the circumscribed approximation of a quarter arc of radius r, cut into `segments`
// pieces, lies outside the exact arc at most: r (1 / cos(pi / (4 segments)) - 1).
double arc_overshoot(double radius, int segments);

// The square grown by `radius` (the Minkowski sum with a disc: a rounded square), approximated
// by the polygon circumscribed about it: each corner arc becomes `arc_segments` tangent edges.
// The polygon contains the exact rounded square (so paths around it are never shorter than
// exact) and lies within arc_overshoot(radius, arc_segments) of it. radius 0 gives the square.
ConvexPolygon grow_square(const Square& square, double radius, int arc_segments);

// True if p lies strictly inside the polygon by more than `eps`.
bool strictly_inside(const ConvexPolygon& polygon, const Vec2& p_F, double eps);

// True if the segment a-b passes through the polygon's interior (deeper than `eps`); running
// along an edge or touching a vertex does not count.
bool segment_enters(const ConvexPolygon& polygon, const Vec2& a_F, const Vec2& b_F, double eps);

// True if the closed axis-aligned box [lo, hi] meets the polygon's open interior.
bool box_meets_interior(const ConvexPolygon& polygon, const Vec2& lo_F, const Vec2& hi_F);

// Length of a polyline.
double polyline_length(const std::vector<Vec2>& points_F);

}  // namespace cmasim::planner::grid2d
