#include "cmasim/planner/grid2d/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cmasim::planner::grid2d {

double arc_overshoot(double radius, int segments) {
  const double half_step = std::numbers::pi / (4.0 * std::max(1, segments));
  return radius * (1.0 / std::cos(half_step) - 1.0);
}

ConvexPolygon grow_square(const Square& square, double radius, int arc_segments) {
  ConvexPolygon out;
  const Vec2& c = square.center_F;
  const double h = square.half;
  // Corners counter-clockwise from lower-right; corner k's arc spans angles [k-1, k] * 90 deg
  // measured from +x, starting at -90 deg for the lower-right corner.
  const Vec2 corners[4] = {c + Vec2(h, -h), c + Vec2(h, h), c + Vec2(-h, h), c + Vec2(-h, -h)};
  if (radius <= 0.0) {
    out.vertices_F.assign(std::begin(corners), std::end(corners));
    return out;
  }
  const int n = std::max(1, arc_segments);
  const double step = 0.5 * std::numbers::pi / n;
  // Tangent lines at angles j*step meet at (j+1/2)*step, at distance r / cos(step/2) from the
  // arc's centre: the vertices of the circumscribed polygon.
  const double reach = radius / std::cos(0.5 * step);
  out.vertices_F.reserve(4 * n);
  for (int k = 0; k < 4; ++k) {
    const double start = -0.5 * std::numbers::pi + k * 0.5 * std::numbers::pi;
    for (int j = 0; j < n; ++j) {
      const double a = start + (j + 0.5) * step;
      out.vertices_F.push_back(corners[k] + reach * Vec2(std::cos(a), std::sin(a)));
    }
  }
  return out;
}

namespace {
// Outward unit normal of edge i (from vertex i to i+1) and its offset: n.x <= d inside.
inline void edge_plane(const ConvexPolygon& p, std::size_t i, Vec2& n, double& d) {
  const Vec2& a = p.vertices_F[i];
  const Vec2& b = p.vertices_F[(i + 1) % p.vertices_F.size()];
  const Vec2 e = b - a;
  n = Vec2(e.y(), -e.x()).normalized();
  d = n.dot(a);
}
}  // namespace

bool strictly_inside(const ConvexPolygon& polygon, const Vec2& p_F, double eps) {
  if (polygon.vertices_F.size() < 3) return false;
  for (std::size_t i = 0; i < polygon.vertices_F.size(); ++i) {
    Vec2 n;
    double d;
    edge_plane(polygon, i, n, d);
    if (n.dot(p_F) - d >= -eps) return false;
  }
  return true;
}

bool segment_enters(const ConvexPolygon& polygon, const Vec2& a_F, const Vec2& b_F, double eps) {
  if (polygon.vertices_F.size() < 3) return false;
  // Cyrus-Beck: the parameter interval where the segment is deeper than eps inside every edge.
  double t0 = 0.0, t1 = 1.0;
  const Vec2 ab = b_F - a_F;
  for (std::size_t i = 0; i < polygon.vertices_F.size(); ++i) {
    Vec2 n;
    double d;
    edge_plane(polygon, i, n, d);
    const double fa = n.dot(a_F) - d + eps;  // inside (deep) where f < 0
    const double df = n.dot(ab);
    if (std::abs(df) < 1e-300) {
      if (fa >= 0.0) return false;
      continue;
    }
    const double t = -fa / df;
    if (df > 0.0) {
      t1 = std::min(t1, t);
    } else {
      t0 = std::max(t0, t);
    }
    if (t0 >= t1) return false;
  }
  return t1 - t0 > 1e-12;
}

bool box_meets_interior(const ConvexPolygon& polygon, const Vec2& lo_F, const Vec2& hi_F) {
  if (polygon.vertices_F.size() < 3) return false;
  // Separating axis test; touching (projections meeting at one value) is a separation.
  double pmin_x = polygon.vertices_F[0].x(), pmax_x = pmin_x;
  double pmin_y = polygon.vertices_F[0].y(), pmax_y = pmin_y;
  for (const Vec2& v : polygon.vertices_F) {
    pmin_x = std::min(pmin_x, v.x());
    pmax_x = std::max(pmax_x, v.x());
    pmin_y = std::min(pmin_y, v.y());
    pmax_y = std::max(pmax_y, v.y());
  }
  if (pmax_x <= lo_F.x() || pmin_x >= hi_F.x() || pmax_y <= lo_F.y() || pmin_y >= hi_F.y())
    return false;
  const Vec2 box[4] = {lo_F, Vec2(hi_F.x(), lo_F.y()), hi_F, Vec2(lo_F.x(), hi_F.y())};
  for (std::size_t i = 0; i < polygon.vertices_F.size(); ++i) {
    Vec2 n;
    double d;
    edge_plane(polygon, i, n, d);
    double box_min = n.dot(box[0]);
    for (const Vec2& q : box) box_min = std::min(box_min, n.dot(q));
    if (box_min >= d - 1e-12) return false;
  }
  return true;
}

double polyline_length(const std::vector<Vec2>& points_F) {
  double length = 0.0;
  for (std::size_t i = 1; i < points_F.size(); ++i)
    length += (points_F[i] - points_F[i - 1]).norm();
  return length;
}

}  // namespace cmasim::planner::grid2d
