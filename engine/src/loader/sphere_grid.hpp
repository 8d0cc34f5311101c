#pragma once
// A uniform hash grid of spheres, for overlap queries while placing obstacles and checking
// spawns (a world may hold up to 1e5 of each, so pairwise checks would be too slow).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "cmasim/engine/world_spec.hpp"

namespace cmasim::loader {

class SphereGrid {
 public:
  // `cell` should be about twice the typical radius [m].
  explicit SphereGrid(double cell);
  void add(const Vec3& centre, double radius, int id);
  // The index (in order of add) of a sphere overlapping this one (|c - c_i| < r + r_i), or -1.
  int find_overlap(const Vec3& centre, double radius) const;
  int id(int index) const { return items_[index].id; }
  // Calls visit(index) for every sphere overlapping this one until visit returns true; returns
  // whether it did.
  template <class Visit>
  bool any_overlap(const Vec3& centre, double radius, Visit&& visit) const;

 private:
  std::uint64_t key(std::int64_t ix, std::int64_t iy, std::int64_t iz) const;
  std::int64_t cell_index(double x) const;
  struct Item {
    Vec3 centre;
    double radius;
    int id;
  };
  double cell_;
  double small_max_radius_ = 0.0;  // largest radius among the items in cells_
  std::vector<Item> items_;
  std::unordered_map<std::uint64_t, std::vector<int>> cells_;
  std::vector<int> large_;  // items larger than half a cell, checked one by one
};

template <class Visit>
bool SphereGrid::any_overlap(const Vec3& c, double r, Visit&& visit) const {
  const auto hit = [&](int i) {
    const Item& it = items_[i];
    const double d = r + it.radius;
    return (c - it.centre).squaredNorm() < d * d && visit(i);
  };
  for (int i : large_)
    if (hit(i)) return true;
  if (cells_.empty()) return false;
  const double reach = r + small_max_radius_;
  const std::int64_t k =
      std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(reach / cell_)));
  if (k > 32) {  // a huge query: scanning the items is cheaper than the cells
    for (const auto& [cell_key, list] : cells_)
      for (int i : list)
        if (hit(i)) return true;
    return false;
  }
  const std::int64_t cx = cell_index(c.x()), cy = cell_index(c.y()), cz = cell_index(c.z());
  for (std::int64_t ix = cx - k; ix <= cx + k; ++ix)
    for (std::int64_t iy = cy - k; iy <= cy + k; ++iy)
      for (std::int64_t iz = cz - k; iz <= cz + k; ++iz) {
        auto it = cells_.find(key(ix, iy, iz));
        if (it == cells_.end()) continue;
        for (int i : it->second)
          if (hit(i)) return true;
      }
  return false;
}

}  // namespace cmasim::loader
