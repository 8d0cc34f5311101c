#pragma once
// Checks shared by the grid search tests: a grid path (every move an allowed 8-connected move,
// no corner cutting) and an any-angle path (every segment in line of sight).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include "cmasim/planner/grid2d/grid_search.hpp"

namespace cmasim::test {

using planner::grid2d::Cell;
using planner::grid2d::OccupancyGrid;

// Start to goal, each step to one of the 8 neighbours, never into a blocked cell nor diagonally
// past one. Returns the path's octile length in cell units (straight and diagonal moves counted
// apart, summed as grid_search does), or -1 after a failure.
inline double expect_valid_grid_path(const OccupancyGrid& grid, const std::vector<Cell>& cells,
                                     const Cell& start, const Cell& goal) {
  if (cells.empty() || !(cells.front() == start) || !(cells.back() == goal)) {
    ADD_FAILURE() << "path does not run from start to goal";
    return -1.0;
  }
  long straight = 0, diagonal = 0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const Cell& b = cells[i];
    if (grid.blocked(b.x, b.y)) {
      ADD_FAILURE() << "blocked cell " << b.x << "," << b.y;
      return -1.0;
    }
    if (i == 0) continue;
    const Cell& a = cells[i - 1];
    const int dx = b.x - a.x, dy = b.y - a.y;
    if (std::abs(dx) > 1 || std::abs(dy) > 1 || (dx == 0 && dy == 0)) {
      ADD_FAILURE() << "not a move: " << a.x << "," << a.y << " -> " << b.x << "," << b.y;
      return -1.0;
    }
    if (dx != 0 && dy != 0) {
      if (grid.blocked(a.x + dx, a.y) || grid.blocked(a.x, a.y + dy)) {
        ADD_FAILURE() << "corner cut: " << a.x << "," << a.y << " -> " << b.x << "," << b.y;
        return -1.0;
      }
      ++diagonal;
    } else {
      ++straight;
    }
  }
  return straight + diagonal * std::sqrt(2.0);
}

// Start to goal, every segment between turning points in line of sight (grid2d::line_of_sight,
// the corner rule of a diagonal move). Returns the Euclidean length in cell units, or -1.
inline double expect_valid_any_angle_path(const OccupancyGrid& grid, const std::vector<Cell>& cells,
                                          const Cell& start, const Cell& goal) {
  if (cells.empty() || !(cells.front() == start) || !(cells.back() == goal)) {
    ADD_FAILURE() << "path does not run from start to goal";
    return -1.0;
  }
  double length = 0.0;
  for (std::size_t i = 1; i < cells.size(); ++i) {
    const Cell& a = cells[i - 1];
    const Cell& b = cells[i];
    if (!planner::grid2d::line_of_sight(grid, a, b)) {
      ADD_FAILURE() << "no line of sight: " << a.x << "," << a.y << " -> " << b.x << "," << b.y;
      return -1.0;
    }
    length += std::hypot(double(b.x - a.x), double(b.y - a.y));
  }
  return length;
}

}  // namespace cmasim::test
