#include "cmasim/planner/grid2d/visibility_graph.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cmasim::planner::grid2d {
namespace {

struct Node {
  Vec2 p;
  int polygon = -1;  // owner, -1 for start and goal
  Vec2 prev, next;   // the owner's neighbouring vertices
};

struct Box {
  Vec2 lo, hi;
};

double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// A shortest path leaves a polygon vertex only along a supporting line of that polygon: both
// neighbouring vertices on one side of the line (or on it).
bool tangent_at(const Node& n, const Vec2& other, double eps) {
  if (n.polygon < 0) return true;
  const Vec2 d = other - n.p;
  const double c1 = cross(d, n.prev - n.p), c2 = cross(d, n.next - n.p);
  return !((c1 > eps && c2 < -eps) || (c1 < -eps && c2 > eps));
}

}  // namespace

VisibilityPath visibility_shortest_path(std::span<const ConvexPolygon> obstacles,
                                        const Vec2& start_F, const Vec2& goal_F,
                                        const Vec2& field_lo_F, const Vec2& field_hi_F) {
  const double scale = std::max({1.0, (field_hi_F - field_lo_F).cwiseAbs().maxCoeff()});
  const double eps = 1e-9 * scale;
  std::vector<Box> boxes;
  boxes.reserve(obstacles.size());
  for (const ConvexPolygon& poly : obstacles) {
    Box b{poly.vertices_F.empty() ? Vec2::Zero() : poly.vertices_F[0], Vec2::Zero()};
    b.hi = b.lo;
    for (const Vec2& v : poly.vertices_F) {
      b.lo = b.lo.cwiseMin(v);
      b.hi = b.hi.cwiseMax(v);
    }
    boxes.push_back(b);
  }
  const auto blocked_point = [&](const Vec2& p) {
    for (const ConvexPolygon& poly : obstacles)
      if (strictly_inside(poly, p, eps)) return true;
    return false;
  };
  VisibilityPath out;
  if (blocked_point(start_F) || blocked_point(goal_F)) return out;

  std::vector<Node> nodes;
  nodes.push_back({start_F, -1, start_F, start_F});
  nodes.push_back({goal_F, -1, goal_F, goal_F});
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    const std::vector<Vec2>& v = obstacles[k].vertices_F;
    if (v.size() < 3) continue;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const Vec2& p = v[i];
      const bool in_field = (p.array() >= field_lo_F.array() - eps).all() &&
                            (p.array() <= field_hi_F.array() + eps).all();
      if (!in_field || blocked_point(p)) continue;
      nodes.push_back(
          {p, static_cast<int>(k), v[(i + v.size() - 1) % v.size()], v[(i + 1) % v.size()]});
    }
  }
  const auto visible = [&](const Node& a, const Node& b) {
    if (!tangent_at(a, b.p, eps) || !tangent_at(b, a.p, eps)) return false;
    const Vec2 lo = a.p.cwiseMin(b.p), hi = a.p.cwiseMax(b.p);
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      const Box& bx = boxes[k];
      if (bx.hi.x() <= lo.x() || bx.lo.x() >= hi.x() || bx.hi.y() <= lo.y() || bx.lo.y() >= hi.y())
        continue;
      if (segment_enters(obstacles[k], a.p, b.p, eps)) return false;
    }
    return true;
  };

  // A* over the implicit complete graph (edges tested when a node is expanded); the graph is
  // small enough that a linear scan for the best open node beats a heap's bookkeeping.
  const std::size_t n = nodes.size();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> g(n, kInf);
  std::vector<int> parent(n, -1);
  std::vector<std::uint8_t> closed(n, 0);
  g[0] = 0.0;
  for (;;) {
    int best = -1;
    double best_f = kInf;
    for (std::size_t i = 0; i < n; ++i) {
      if (closed[i] || g[i] == kInf) continue;
      const double f = g[i] + (nodes[i].p - goal_F).norm();
      if (f < best_f) {
        best_f = f;
        best = static_cast<int>(i);
      }
    }
    if (best < 0) return out;
    if (best == 1) break;
    closed[best] = 1;
    for (std::size_t j = 0; j < n; ++j) {
      if (closed[j]) continue;
      const double candidate = g[best] + (nodes[j].p - nodes[best].p).norm();
      if (candidate >= g[j]) continue;
      if (!visible(nodes[best], nodes[j])) continue;
      g[j] = candidate;
      parent[j] = best;
    }
  }
  out.found = true;
  for (int i = 1; i >= 0; i = parent[i]) out.points_F.push_back(nodes[i].p);
  std::reverse(out.points_F.begin(), out.points_F.end());
  out.length = polyline_length(out.points_F);
  return out;
}

}  // namespace cmasim::planner::grid2d
