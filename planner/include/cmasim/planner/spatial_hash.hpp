#pragma once
// A uniform grid over the bounding box of the items, rebuilt every tick by a counting sort (so a
// build is O(items + cells) and the storage is reused). Items are indices; within a cell they are
// kept in index order, so every query visits items in an order that depends only on the data, not
// on who asks or in which order the members were listed. Nothing allocates once the capacities
// are reached (see reserve()).
//
// Two ways to fill it:
// - build_points: each item is a point in exactly one cell; query a box to find every point in it
//   (a point within r of q lies in the box q +- r). Each item is visited at most once per query.
// - build_boxes: each item covers every cell its box overlaps; query a single point to find every
//   item whose box may contain it (each item at most once, since a point lies in one cell).
// Planar: z is ignored (one layer of cells).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "cmasim/planner/types.hpp"

namespace cmasim::planner {

class SpatialHash {
 public:
  // Preallocates for `items` items, `entries` cell entries (build_boxes) and `cells` grid cells.
  void reserve(std::size_t items, std::size_t entries, std::size_t cells);

  void build_points(std::span<const Vec3> p_W, double cell, bool planar);
  void build_boxes(std::span<const Vec3> lo_W, std::span<const Vec3> hi_W, double cell,
                   bool planar);

  // Calls f(item) for every item stored in a cell that overlaps [lo_W, hi_W].
  template <class F>
  void for_each_in_box(const Vec3& lo_W, const Vec3& hi_W, F&& f) const {
    if (cells_ == 0) return;
    int a[3], b[3];
    for (int k = 0; k < 3; ++k) {
      a[k] = coord(lo_W[k], k);
      b[k] = coord(hi_W[k], k);
    }
    for (int z = a[2]; z <= b[2]; ++z)
      for (int y = a[1]; y <= b[1]; ++y) {
        const std::size_t row = (static_cast<std::size_t>(z) * n_[1] + y) * n_[0];
        const std::uint32_t begin = start_[row + a[0]];
        const std::uint32_t end = start_[row + b[0] + 1];
        for (std::uint32_t e = begin; e < end; ++e) f(static_cast<int>(entries_[e]));
      }
  }

  template <class F>
  void for_each_at(const Vec3& q_W, F&& f) const {
    for_each_in_box(q_W, q_W, f);
  }

  // For nearest-item searches over build_points: visits the cells in rings of growing Chebyshev
  // distance (in cells) from q_W's cell, calling f(item) for each item in them. Before each ring
  // after the first it calls go_on(d), where d is a lower bound on the distance from q_W to every
  // point not visited yet, and stops if that returns false; it also stops once every cell has
  // been visited. (Unvisited cells lie beyond a face of the visited block that is not the
  // grid's edge; d is the distance to the nearest such face, made a little smaller so that
  // rounding in coord() cannot make it an overestimate.)
  template <class F, class GoOn>
  void for_each_by_ring(const Vec3& q_W, F&& f, GoOn&& go_on) const {
    if (cells_ == 0) return;
    int c[3];
    for (int k = 0; k < 3; ++k) c[k] = coord(q_W[k], k);
    for (int ring = 0;; ++ring) {
      if (ring > 0) {
        double bound = std::numeric_limits<double>::infinity();
        for (int k = 0; k < 3; ++k) {
          if (c[k] + ring - 1 < n_[k] - 1)
            bound = std::min(bound, origin_[k] + (c[k] + ring) * cell_ - q_W[k]);
          if (c[k] - ring + 1 > 0)
            bound = std::min(bound, q_W[k] - (origin_[k] + (c[k] - ring + 1) * cell_));
        }
        if (bound == std::numeric_limits<double>::infinity()) return;  // all visited
        if (!go_on(std::max(0.0, bound - 1e-9 * (cell_ + std::abs(q_W.norm()))))) return;
      }
      const int z0 = std::max(c[2] - ring, 0), z1 = std::min(c[2] + ring, n_[2] - 1);
      const int y0 = std::max(c[1] - ring, 0), y1 = std::min(c[1] + ring, n_[1] - 1);
      const int x0 = std::max(c[0] - ring, 0), x1 = std::min(c[0] + ring, n_[0] - 1);
      for (int z = z0; z <= z1; ++z)
        for (int y = y0; y <= y1; ++y) {
          const std::size_t row = (static_cast<std::size_t>(z) * n_[1] + y) * n_[0];
          const auto visit = [&](int a, int b) {
            for (std::uint32_t e = start_[row + a]; e < start_[row + b + 1]; ++e)
              f(static_cast<int>(entries_[e]));
          };
          if (std::abs(z - c[2]) == ring || std::abs(y - c[1]) == ring) {
            visit(x0, x1);  // a face row of the ring: all of it
          } else {          // an inner row: only its two ends belong to this ring
            if (c[0] - ring >= 0) visit(c[0] - ring, c[0] - ring);
            if (ring > 0 && c[0] + ring < n_[0]) visit(c[0] + ring, c[0] + ring);
          }
        }
    }
  }

  double cell_size() const { return cell_; }
  std::size_t cell_count() const { return cells_; }

 private:
  int coord(double x, int k) const {
    if (n_[k] == 1) return 0;
    const double c = std::floor((x - origin_[k]) * inv_cell_);
    if (!(c >= 0.0)) return 0;  // also catches NaN
    return c >= n_[k] - 1 ? n_[k] - 1 : static_cast<int>(c);
  }
  // Sets origin_, n_, cell_ from the bounds, growing the cell until the grid fits max_cells_.
  void layout(Vec3 lo, Vec3 hi, double cell, bool planar, std::size_t item_count);

  Vec3 origin_ = Vec3::Zero();
  double cell_ = 1.0, inv_cell_ = 1.0;
  int n_[3] = {1, 1, 1};
  std::size_t cells_ = 0;
  std::vector<std::uint32_t> start_;    // cells_ + 1 prefix sums (row-major x fastest)
  std::vector<std::uint32_t> entries_;  // item indices grouped by cell
  std::vector<std::uint32_t> item_cell_;
};

}  // namespace cmasim::planner
