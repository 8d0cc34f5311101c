#pragma once
// A multi-level hash grid of spheres, for overlap queries while placing obstacles and checking
// spawns (a world may hold up to 1e5 of each, so pairwise checks would be too slow). Level L
// has cells of cell0 * 2^L; a sphere goes to the finest level whose cells are at least its
// diameter, so tiny and huge spheres mixed stay cheap to query. Every query counts the cells and
// spheres it visits (work()), so callers can bound the cost of adversarial inputs.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "cmasim/spec/world_spec.hpp"

namespace cmasim::loader {

class SphereGrid {
 public:
  // `cell` is the finest cell size [m]; about twice the smallest typical radius.
  explicit SphereGrid(double cell);
  void add(const Vec3& centre, double radius, int id);
  // The index (in order of add) of a sphere overlapping this one (|c - c_i| < r + r_i), or -1.
  int find_overlap(const Vec3& centre, double radius) const;
  int id(int index) const { return items_[index].id; }
  // Calls visit(index) for every sphere overlapping this one until visit returns true; returns
  // whether it did.
  template <class Visit>
  bool any_overlap(const Vec3& centre, double radius, Visit&& visit) const;
  // Cells looked up plus spheres tested by all queries so far.
  std::uint64_t work() const { return work_; }

 private:
  static constexpr int kLevels = 48;  // cell0 * 2^47: beyond any arena
  struct Item {
    Vec3 centre;
    double radius;
    int id;
  };
  // The cells of one level: an open-addressing hash table from cell key to the first sphere in
  // the cell; next_[i] chains the spheres of a cell. Flat arrays, so 1e5 spheres cost a few
  // allocations rather than one per cell.
  struct Level {
    double cell = 0.0;
    double max_radius = 0.0;
    std::vector<int> items;             // indices into items_, for levels scanned whole
    std::vector<std::uint64_t> keys;    // kEmpty or a cell key; size a power of two
    std::vector<int> heads;             // first sphere of the cell, parallel to keys
    int head(std::uint64_t key) const;  // -1 if the cell is empty
    void insert(std::uint64_t key, int index, std::vector<int>& next);
  };
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  static std::uint64_t key(std::int64_t ix, std::int64_t iy, std::int64_t iz);
  static std::int64_t cell_index(double x, double cell);
  std::vector<Item> items_;
  std::vector<int> next_;      // next sphere in the same cell, or -1
  std::vector<Level> levels_;  // levels_[L].cell = cell0 * 2^L; grown on demand
  mutable std::uint64_t work_ = 0;
  double cell0_;
};

template <class Visit>
bool SphereGrid::any_overlap(const Vec3& c, double r, Visit&& visit) const {
  const auto hit = [&](int i) {
    ++work_;
    const Item& it = items_[i];
    const double d = r + it.radius;
    return (c - it.centre).squaredNorm() < d * d && visit(i);
  };
  for (const Level& level : levels_) {
    if (level.items.empty()) continue;
    const double reach = r + level.max_radius;
    const double kd = std::max(1.0, std::ceil(reach / level.cell));
    // A query much larger than the cells: scanning the level's spheres is cheaper (NaN too).
    if (!(kd <= 32.0) || std::pow(2.0 * kd + 1.0, 3) > static_cast<double>(level.items.size())) {
      for (int i : level.items)
        if (hit(i)) return true;
      continue;
    }
    const auto k = static_cast<std::int64_t>(kd);
    const std::int64_t cx = cell_index(c.x(), level.cell), cy = cell_index(c.y(), level.cell),
                       cz = cell_index(c.z(), level.cell);
    for (std::int64_t ix = cx - k; ix <= cx + k; ++ix)
      for (std::int64_t iy = cy - k; iy <= cy + k; ++iy)
        for (std::int64_t iz = cz - k; iz <= cz + k; ++iz) {
          ++work_;
          for (int i = level.head(key(ix, iy, iz)); i >= 0; i = next_[i])
            if (hit(i)) return true;
        }
  }
  return false;
}

}  // namespace cmasim::loader
