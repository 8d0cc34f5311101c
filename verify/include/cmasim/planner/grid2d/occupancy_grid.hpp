#pragma once
// An occupancy grid: square cells, row-major, cell (x, y) covers
// [origin + x*cell, origin + (x+1)*cell] x [origin + y*cell, origin + (y+1)*cell].
// Planners move between cell centres.
#include <cstdint>
#include <span>
#include <vector>

#include "cmasim/planner/grid2d/geometry.hpp"

namespace cmasim::planner::grid2d {

struct Cell {
  int x = 0;
  int y = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  OccupancyGrid(int width, int height, double cell_size, const Vec2& origin_F = Vec2::Zero());

  int width() const { return width_; }
  int height() const { return height_; }
  double cell_size() const { return cell_; }
  const Vec2& origin() const { return origin_F_; }

  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  // Cells outside the grid count as blocked.
  bool blocked(int x, int y) const {
    return !inside(x, y) || cells_[static_cast<std::size_t>(y) * width_ + x] != 0;
  }
  void set_blocked(int x, int y, bool value) {
    cells_[static_cast<std::size_t>(y) * width_ + x] = value ? 1 : 0;
  }
  Vec2 center(const Cell& c) const { return origin_F_ + cell_ * Vec2(c.x + 0.5, c.y + 0.5); }
  // The cell containing p (may lie outside the grid).
  Cell cell_of(const Vec2& p_F) const;
  int blocked_count() const;

  // Blocks every cell whose closed square meets the polygon's interior, so a path through free
  // cells never enters the polygon (free-cell paths are feasible in the continuous field).
  void block_polygon(const ConvexPolygon& polygon);

 private:
  int width_ = 0;
  int height_ = 0;
  double cell_ = 1.0;
  Vec2 origin_F_ = Vec2::Zero();
  std::vector<std::uint8_t> cells_;
};

// A grid over the field [0, width] x [0, height] with cells of `cell_size`, every polygon
// blocked. Width and height must be whole multiples of the cell size (rounded otherwise).
OccupancyGrid rasterize(double field_width, double field_height, double cell_size,
                        std::span<const ConvexPolygon> polygons);

}  // namespace cmasim::planner::grid2d
