#include "cmasim/planner/grid2d/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>

namespace cmasim::planner::grid2d {

OccupancyGrid::OccupancyGrid(int width, int height, double cell_size, const Vec2& origin_F)
    : width_(std::max(0, width)),
      height_(std::max(0, height)),
      cell_(cell_size),
      origin_F_(origin_F),
      cells_(static_cast<std::size_t>(width_) * height_, 0) {}

Cell OccupancyGrid::cell_of(const Vec2& p_F) const {
  const Vec2 q = (p_F - origin_F_) / cell_;
  return {static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y()))};
}

int OccupancyGrid::blocked_count() const {
  return static_cast<int>(std::count(cells_.begin(), cells_.end(), std::uint8_t{1}));
}

void OccupancyGrid::block_polygon(const ConvexPolygon& polygon) {
  if (polygon.vertices_F.size() < 3) return;
  Vec2 lo = polygon.vertices_F[0], hi = lo;
  for (const Vec2& v : polygon.vertices_F) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Cell a = cell_of(lo), b = cell_of(hi);
  for (int y = std::max(0, a.y); y <= std::min(height_ - 1, b.y); ++y) {
    for (int x = std::max(0, a.x); x <= std::min(width_ - 1, b.x); ++x) {
      const Vec2 cell_lo = origin_F_ + cell_ * Vec2(x, y);
      const Vec2 cell_hi = cell_lo + Vec2(cell_, cell_);
      if (box_meets_interior(polygon, cell_lo, cell_hi)) set_blocked(x, y, true);
    }
  }
}

OccupancyGrid rasterize(double field_width, double field_height, double cell_size,
                        std::span<const ConvexPolygon> polygons) {
  OccupancyGrid grid(static_cast<int>(std::lround(field_width / cell_size)),
                     static_cast<int>(std::lround(field_height / cell_size)), cell_size);
  for (const ConvexPolygon& p : polygons) grid.block_polygon(p);
  return grid;
}

}  // namespace cmasim::planner::grid2d
