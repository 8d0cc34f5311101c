#pragma once
// The original one-shot A* / Theta* of grid_search.cpp before GridSearcher (commit 6a5cf67),
// kept verbatim as the reference the fast searcher must reproduce exactly: same lengths, same
// cells, same expansion counts (grid_search_test.cpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "cmasim/planner/grid2d/grid_search.hpp"

namespace cmasim::test::reference {

using planner::grid2d::Cell;
using planner::grid2d::GridPath;
using planner::grid2d::line_of_sight;
using planner::grid2d::OccupancyGrid;
using planner::grid2d::octile;
using planner::grid2d::TieBreak;
using planner::grid2d::Vec2;

namespace detail {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};

struct OpenEntry {
  double f;
  double g;
  int index;
};

// Search state over all cells, sized once per search.
struct SearchState {
  std::vector<double> g;
  std::vector<int> parent;
  std::vector<std::uint8_t> closed;
  std::vector<OpenEntry> heap;
  explicit SearchState(std::size_t n) : g(n, kInf), parent(n, -1), closed(n, 0) {
    heap.reserve(1024);
  }
};

// std heap is a max-heap: "less" means "expanded later".
struct Later {
  TieBreak tie;
  bool operator()(const OpenEntry& a, const OpenEntry& b) const {
    if (a.f != b.f) return a.f > b.f;
    if (a.g != b.g) return tie == TieBreak::LargerG ? a.g < b.g : a.g > b.g;
    return a.index > b.index;
  }
};

inline bool move_allowed(const OccupancyGrid& grid, int x, int y, int dx, int dy) {
  if (grid.blocked(x + dx, y + dy)) return false;
  if (dx != 0 && dy != 0 && (grid.blocked(x + dx, y) || grid.blocked(x, y + dy))) return false;
  return true;
}

// The correctly rounded distance, as GridSearcher computes it (dx^2 + dy^2 is exact; std::hypot,
// which the original used, differs from it in the last bit for 0.6% of the pairs below 1024).
inline double euclid(const Cell& a, const Cell& b) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return std::sqrt(dx * dx + dy * dy);
}

inline GridPath finish(const OccupancyGrid& grid, const SearchState& s, int goal_index,
                       bool any_angle, int expanded) {
  GridPath path;
  path.expanded = expanded;
  if (goal_index < 0) return path;
  path.found = true;
  const int w = grid.width();
  for (int i = goal_index; i >= 0; i = s.parent[i] == i ? -1 : s.parent[i])
    path.cells.push_back({i % w, i / w});
  std::reverse(path.cells.begin(), path.cells.end());
  // Sum straight and diagonal moves separately so octile lengths come out exact to rounding.
  long straight = 0, diagonal = 0;
  double any = 0.0;
  for (std::size_t i = 1; i < path.cells.size(); ++i) {
    const Cell& a = path.cells[i - 1];
    const Cell& b = path.cells[i];
    if (any_angle) {
      any += euclid(a, b);
    } else if (a.x != b.x && a.y != b.y) {
      ++diagonal;
    } else {
      ++straight;
    }
  }
  const double cell_units = any_angle ? any : straight + diagonal * std::numbers::sqrt2;
  path.length = cell_units * grid.cell_size();
  path.points_F.reserve(path.cells.size());
  for (const Cell& c : path.cells) path.points_F.push_back(grid.center(c));
  return path;
}

inline GridPath search(const OccupancyGrid& grid, const Cell& start, const Cell& goal, TieBreak tie,
                       bool any_angle) {
  if (grid.blocked(start.x, start.y) || grid.blocked(goal.x, goal.y)) return {};
  const int w = grid.width();
  const auto index = [w](int x, int y) { return y * w + x; };
  SearchState s(static_cast<std::size_t>(w) * grid.height());
  const Later later{tie};
  const auto h = [&](const Cell& c) { return any_angle ? euclid(c, goal) : octile(c, goal); };
  const int start_index = index(start.x, start.y);
  const int goal_index = index(goal.x, goal.y);
  s.g[start_index] = 0.0;
  s.parent[start_index] = start_index;
  s.heap.push_back({h(start), 0.0, start_index});
  int expanded = 0;
  while (!s.heap.empty()) {
    std::pop_heap(s.heap.begin(), s.heap.end(), later);
    const OpenEntry top = s.heap.back();
    s.heap.pop_back();
    if (s.closed[top.index] || top.g != s.g[top.index]) continue;  // stale entry
    s.closed[top.index] = 1;
    ++expanded;
    if (top.index == goal_index) return finish(grid, s, goal_index, any_angle, expanded);
    const Cell c{top.index % w, top.index / w};
    const int p = s.parent[top.index];
    const Cell pc{p % w, p / w};
    for (int k = 0; k < 8; ++k) {
      if (!move_allowed(grid, c.x, c.y, kDx[k], kDy[k])) continue;
      const Cell n{c.x + kDx[k], c.y + kDy[k]};
      const int ni = index(n.x, n.y);
      if (s.closed[ni]) continue;
      double candidate;
      int parent;
      if (any_angle && p != top.index && line_of_sight(grid, pc, n)) {
        candidate = s.g[p] + euclid(pc, n);  // Theta*'s path 2: straight from the grandparent
        parent = p;
      } else {
        candidate = s.g[top.index] + (k < 4 ? 1.0 : std::numbers::sqrt2);
        parent = top.index;
      }
      if (candidate < s.g[ni]) {
        s.g[ni] = candidate;
        s.parent[ni] = parent;
        s.heap.push_back({candidate + h(n), candidate, ni});
        std::push_heap(s.heap.begin(), s.heap.end(), later);
      }
    }
  }
  return finish(grid, s, -1, any_angle, expanded);
}

}  // namespace detail

inline GridPath astar(const OccupancyGrid& grid, const Cell& start, const Cell& goal,
                      TieBreak tie) {
  return detail::search(grid, start, goal, tie, false);
}

inline GridPath theta_star(const OccupancyGrid& grid, const Cell& start, const Cell& goal,
                           TieBreak tie) {
  return detail::search(grid, start, goal, tie, true);
}

}  // namespace cmasim::test::reference
